#!/usr/bin/env python3
"""The result tables of README.md and docs/*.md, computed by running fesctl.

Usage: scripts/result-tables.py [--fesctl PATH] [--check | --write]   (from the source root)

Every table in a marked region

    <!-- results:NAME -->
    ...
    <!-- /results:NAME -->

is produced here from the commands that compute its numbers (sessions, design, model, ilc);
nothing is typed in by hand. Without options the tables are printed; --write replaces the
regions in the files; --check exits 1 and shows the difference when a committed table is
not what the code now produces (CTest `docs.result_tables`). Python standard library only.
"""
import argparse
import difflib
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Runs:
    """Runs each fesctl command once and keeps its JSON answer."""

    def __init__(self, fesctl, tmp):
        self.fesctl = fesctl
        self.tmp = tmp
        self.cache = {}

    def json(self, *args, allowed=(0,)):
        key = args
        if key not in self.cache:
            p = subprocess.run([self.fesctl, *args], capture_output=True, text=True, cwd=ROOT, timeout=300)
            if p.returncode not in allowed:
                raise SystemExit(f"fesctl {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
            self.cache[key] = json.loads(p.stdout)
        return self.cache[key]

    def session(self, name, config, *extra):
        out = os.path.join(self.tmp, f"run{len(self.cache)}")
        key = ("session", name, config, *extra)
        if key not in self.cache:
            self.cache[key] = self.json("session", name, config, "--out", out, "--no-plots", "--json", *extra)
        return self.cache[key]


def f(x, digits):
    return f"{x:.{digits}f}"


def poly_model(b, f_, nk):
    """0.0037 q⁻⁴/(1 − 0.9854 q⁻¹) for a first-order model."""
    sup = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
    if len(b) != 1 or len(f_) != 2:
        return f"B = {b}, F = {f_}, nk = {nk}"
    return f"{b[0]:.4f} q⁻{str(nk).translate(sup)}/(1 − {-f_[1]:.4f} q⁻¹)"


def sci(x):
    """2·10⁻¹² for a tiny number, 20.2 otherwise."""
    if abs(x) >= 0.01:
        return f(x, 1)
    sup = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    mantissa, exponent = f"{x:.0e}".split("e")
    return f"{mantissa}·10{str(int(exponent)).translate(sup)}"


def margins(m):
    return f"{f(m['gain'], 1)}, {f(m['phase_deg'], 0)}°, {f(m['max_sensitivity'], 2)}"


def isotonic(runs):
    return {"S1": runs.session("isotonic-cadence", "examples/isotonic_cadence.toml"),
            "S2": runs.session("isotonic-cadence", "examples/isotonic_cadence_s2.toml")}


def ripple(d, key, which):
    return d["ripple"][which][key]


def table_isotonic_summary(runs):
    s = isotonic(runs)
    rows = [
        ("identified model", lambda d: poly_model(d["model"]["B"], d["model"]["F"], d["model"]["nk"])),
        ("(at 2002 Tabelle 2, printed)", None),
        ("margins with S_d (gain, phase, max\\|S\\|)", lambda d: margins(d["margins"])),
        ("CT rise time (t_rF = 2 s)", lambda d: f"{f(d['ct']['rise_time_s'], 2)} s"),
        ("CT RMS / steady-state error",
         lambda d: f"{f(d['ct']['rms_error_rpm'], 1)} / {f(d['ct']['steady_state_error_rpm'], 2)} rpm"),
        ("DR max deviation with / without S_d",
         lambda d: f"{f(d['dr']['max_deviation_rpm'], 1)} / {f(d['dr_without_sd']['max_deviation_rpm'], 1)} rpm"),
        ("ripple at 5.24 rad/s in the pulse width, with / without S_d",
         lambda d: f"**{f(ripple(d, 'pulse_width_us', 'with_sd'), 2)} / {f(ripple(d, 'pulse_width_us', 'without_sd'), 2)} µs**"),
        ("ripple at 5.24 rad/s in the cadence, with / without S_d",
         lambda d: f"{f(ripple(d, 'cadence_rpm', 'with_sd'), 2)} / {f(ripple(d, 'cadence_rpm', 'without_sd'), 2)} rpm"),
    ]
    printed = {"S1": "M1: 0.0035 q⁻³/(1 − 0.985 q⁻¹)", "S2": "M2: 0.0039 q⁻³/(1 − 0.968 q⁻¹)"}
    out = ["| | S1 (`examples/isotonic_cadence.toml`) | S2 (`examples/isotonic_cadence_s2.toml`) |", "|---|---|---|"]
    for label, cell in rows:
        cells = [printed[k] if cell is None else cell(s[k]) for k in ("S1", "S2")]
        out.append(f"| {label} | {cells[0]} | {cells[1]} |")
    return out


def table_isotonic_results(runs):
    s = isotonic(runs)

    def rise(d, key):
        per = ", ".join(f(x, 2) for x in d[key]["rise_times_s"])
        return f"{f(d[key]['rise_time_s'], 2)} s ({per})"

    def w_at(d):
        c = d["controller"]
        return f"{sci(c['with_sd']['W_at_cadence_us_per_rpm'])} / {sci(c['without_sd']['W_at_cadence_us_per_rpm'])}"

    rows = [
        ("model", lambda d: poly_model(d["model"]["B"], d["model"]["F"], d["model"]["nk"])),
        ("validation fit (accepted from identification.min_fit_percent)",
         lambda d: f"{f(d['model']['acceptance']['fit_percent'], 1)} % (≥ {d['model']['acceptance']['min_fit_percent']:g} %)"),
        ("DC gain, τ, rise time", lambda d: f"{f(d['model']['dc_gain'], 3)} rpm/µs, {f(d['model']['time_constant_s'], 2)} s, "
                                         f"{f(d['model']['rise_time_s'], 2)} s"),
        ("margins with S_d (gain, phase, max\\|S\\|)", lambda d: margins(d["margins"])),
        ("margins without S_d", lambda d: margins(d["controller"]["without_sd"]["margins"])),
        ("\\|W(5.24 rad/s)\\| with / without S_d [µs/rpm]", w_at),
        ("CT rise time with S_d (mean; per step)", lambda d: rise(d, "ct")),
        ("CT rise time without S_d", lambda d: f"{f(d['ct_without_sd']['rise_time_s'], 2)} s"),
        ("CT RMS error / steady-state error",
         lambda d: f"{f(d['ct']['rms_error_rpm'], 1)} / {f(d['ct']['steady_state_error_rpm'], 2)} rpm"),
        ("DR max deviation with / without S_d",
         lambda d: f"{f(d['dr']['max_deviation_rpm'], 1)} / {f(d['dr_without_sd']['max_deviation_rpm'], 1)} rpm"),
        ("ripple at ω_d, cadence, with / without S_d",
         lambda d: f"{f(ripple(d, 'cadence_rpm', 'with_sd'), 2)} / {f(ripple(d, 'cadence_rpm', 'without_sd'), 2)} rpm"),
        ("ripple at ω_d, pulse width, with / without S_d",
         lambda d: f"**{f(ripple(d, 'pulse_width_us', 'with_sd'), 2)} / {f(ripple(d, 'pulse_width_us', 'without_sd'), 2)} µs**"),
        ("pulse width at the nominal load, start → end of DR",
         lambda d: f"{d['dr']['pulse_width_at_initial_resistance']['rise_us']:+.1f} µs"),
    ]
    out = ["| | S1 | S2 (trainer at 0.6 of nominal) |", "|---|---|---|"]
    for label, cell in rows:
        out.append(f"| {label} | {cell(s['S1'])} | {cell(s['S2'])} |")
    return out


def table_reproduced(runs):
    m1 = runs.json("model", "info", "--num", "0.0035", "--den", "1 -0.985", "--nk", "3", "--Ts", "0.05", "--json")
    m2 = runs.json("model", "info", "--num", "0.0039", "--den", "1 -0.968", "--nk", "3", "--Ts", "0.05", "--json")
    lqg = runs.json("design", "examples/design/m1_cadence_lqg.toml", "--json", "--at", "5.24")
    knee = [runs.json("design", f"examples/design/knee_c{i}.toml", "--json", "--plant-gain", "5") for i in (1, 2, 3)]
    rep = runs.json("design", "examples/design/motor_cadence_repetitive.toml", "--json")["repetitive"]
    ilc = runs.json("ilc", "analyze", "--num", "1.0494 -1.0174", "--den", "1 -0.9816", "--nk", "10", "--phase-lead", "10",
                    "--pass-length", "50", "--l1", "0.9", "--l2", "-0.01", "--json")
    foot = {lam: runs.session("drop-foot-ilc", "examples/drop_foot.toml", "--lambda", lam) for lam in ("0.1", "0.6", "1.7")}
    at = lqg["at"][0]

    def stable(d):
        return "stable" if d["stable"] else "unstable"

    def first_full(d):
        n = d["first_full_stride"]
        return f"stride {n}" if n > 0 else "never"

    rows = [
        ("M1 DC gain, 10-90 % rise time (at 2002 Tabelle 2)", "`model info`",
         f"{f(m1['dc_gain'], 3)} rpm/µs, {f(m1['rise_time_s'], 2)} s", "0.233 rpm/µs, 7.29 s"),
        ("M2 DC gain, 10-90 % rise time (at 2002 Tabelle 2)", "`model info`",
         f"{f(m2['dc_gain'], 3)} rpm/µs, {f(m2['rise_time_s'], 3)} s",
         "0.122 rpm/µs, 4.38 s (disagrees with its own model; tests assert the formula)"),
        ("M1 LQG, \\|S\\| and \\|W\\| at 5.24 rad/s (Bild 12)", "`design m1_cadence_lqg.toml --at 5.24`",
         f"{f(at['S'], 3)}, {sci(at['W'])} µs/rpm", "a figure: \\|S\\| = 1, \\|W\\| = 0 at the notch"),
        ("M1 LQG margins (gain, phase, max\\|S\\|)", "`design m1_cadence_lqg.toml`", margins(lqg["margins"]),
         "none printed"),
        ("knee C1 / C2 / C3 gain margins on model (14)", "`design knee_c*.toml`",
         " / ".join(f(k["margins"]["gain"], 2) for k in knee), "none: IFAC 2000 Table 1 lists design parameters only"),
        ("knee C1 / C2 / C3 with the plant gain ×5", "`design knee_c*.toml --plant-gain 5`",
         " / ".join(f"{'stable' if k['robustness'][0]['stable'] else 'unstable'} "
                    f"(max\\|pole\\| {f(k['robustness'][0]['max_pole_radius'], 3)})" for k in knee),
         "none (the paper reports C2 oscillating on the real knee)"),
        ("motor cadence, plug-in repetitive control (N = 75, k_r = 0.2)", "`design motor_cadence_repetitive.toml`",
         f"{'stable' if rep['stable'] else 'unstable'} by (2.68) (ratio {f(rep['worst_ratio'], 2)}); "
         f"{rep['periods_to_10pct']} periods to 10 %", "\"within 6 cycles\" (k_r = 0.2 needs at least 10.3)"),
        ("drop-foot ILC, L_diag: monotone range, best λ, its γ (Bild 6)", "`ilc analyze`",
         f"λ ∈ [0, {f(ilc['monotone_lambda_max'], 3)}], {f(ilc['best_lambda'], 3)}, {f(ilc['best_gamma'], 3)}",
         "a figure"),
        ("drop-foot ILC, γ of L_inv(0.9, −0.01)", "`ilc analyze --l1 0.9 --l2 -0.01`", f(ilc["gamma_inv"], 3),
         "none printed"),
        ("virtual foot: full pass length first reached, λ = 0.1 / 0.6 / 1.7", "`session drop-foot-ilc --lambda`",
         " / ".join(first_full(foot[lam]) for lam in ("0.1", "0.6", "1.7")), "Bild 7: λ = 0.6 within a few strides"),
    ]
    out = ["| quantity | command | fesctl computes | the publication prints |", "|---|---|---|---|"]
    for label, command, ours, printed in rows:
        out.append(f"| {label} | {command} | {ours} | {printed} |")
    return out


def table_design_examples(runs):
    lqg = runs.json("design", "examples/design/m1_cadence_lqg.toml", "--json", "--at", "5.24")
    knee = [runs.json("design", f"examples/design/knee_c{i}.toml", "--json", "--plant-gain", "5") for i in (1, 2, 3)]
    rep = runs.json("design", "examples/design/motor_cadence_repetitive.toml", "--json")["repetitive"]
    at = lqg["at"][0]
    m = lqg["margins"]
    out = ["| file | source | fesctl computes |", "|---|---|---|"]
    out.append(f"| `m1_cadence_lqg.toml` | at 2002 Tabelle 2, M1, rho 0.1, t_obs 1 s, t_rF 2 s | "
               f"`\\|S\\|` = {f(at['S'], 3)}, `\\|W\\|` = {sci(at['W'])} at 5.24 rad/s (Bild 12); "
               f"g_m {f(m['gain'], 1)}, phi_m {f(m['phase_deg'], 1)}°, s_m {f(m['max_sensitivity'], 2)} |")
    out.append(f"| `motor_cadence_repetitive.toml` | thesis §5.7, (5.34), t_r 0.10/0.08 s, N {rep['period_samples']}, "
               f"k_r {rep['gain']} | (2.68) {'holds' if rep['stable'] else 'fails'} (ratio {f(rep['worst_ratio'], 2)}); "
               f"{rep['periods_to_10pct']} periods to 10 % |")
    cells = []
    for i, k in enumerate(knee, 1):
        r = k["robustness"][0]
        cells.append(f"C{i}: g_m {f(k['margins']['gain'], 2)}, x5 {'stable' if r['stable'] else 'unstable'}")
    out.append("| `knee_c1.toml` … `knee_c3.toml` | IFAC 2000 Table 1 (design parameters only) | "
               + "; ".join(cells) + " |")
    return out


def table_pattern_finding(runs):
    d = runs.session("pattern-finding", "examples/pattern_finding.toml")
    out = ["| S1 (`examples/pattern_finding.toml`) | geometric (Table 4.3) | kept | peak force | test current | proposed current |",
           "|---|---|---|---|---|---|"]
    for m in d["muscles"]:
        g = m["geometric_interval_deg"]
        k = m.get("static_interval_deg")
        kept = f"{f(k[0], 0)}-{f(k[1], 0)}°" if k else "none"
        cur = m["proposed_current_mA"]
        out.append(f"| {m['muscle']} | {f(g[0], 0)}-{f(g[1], 0)}° | {kept} | {f(m['peak_force_N'], 1)} N at "
                   f"{f(m['peak_angle_deg'], 0)}° | {f(m['test_current_mA'], 0)} mA | "
                   f"{'-' if cur is None else f(cur, 1) + ' mA'} |")
    return out


def table_latency_sweep(runs):
    s = {"S1": runs.session("latency-sweep", "examples/latency_sweep.toml"),
         "S2": runs.session("latency-sweep", "examples/latency_sweep_s2.toml")}

    def cell(d, k):
        p = d["points"][k]
        if not p["completed"]:
            return f"stopped ({p['stop_reason']})"
        mark = "**" if p["latency_ms"] == d["chosen_latency_ms"] else ""
        return f"{mark}{f(p['mean_cadence_rpm'], 2)} / {f(p['ripple_rpm'], 2)}{mark}"

    out = ["| T_L [ms] | S1: mean / ripple [rpm] | S2: mean / ripple [rpm] |", "|---|---|---|"]
    for k, p in enumerate(s["S1"]["points"]):
        out.append(f"| {f(p['latency_ms'], 0)} | {cell(s['S1'], k)} | {cell(s['S2'], k)} |")
    out.append("")
    for name, d in s.items():
        c = d["chosen"]
        out.append(f"- {name}: chosen **T_L = {f(d['chosen_latency_ms'], 0)} ms** ({f(c['mean_cadence_rpm'], 2)} rpm, "
                   f"ripple {f(c['ripple_rpm'], 2)} rpm, harmonics {f(c['first_harmonic_rpm'], 2)} / "
                   f"{f(c['second_harmonic_rpm'], 2)} rpm); the subject's own pattern uses "
                   f"{f(d['subject_latency_ms'], 0)} ms.")
    return out


def table_strength_training(runs):
    d = runs.session("strength-training", "examples/strength_training.toml")
    out = [f"Week {d['week']} ({d['regime']['daily']}), bout {f(d['elapsed_s'] / 60, 1)} min, "
           f"{d['cycles_completed']} cycles:", "",
           "| muscle | current | pulses | stimulated | fitness at end |", "|---|---|---|---|---|"]
    for m in d["muscles"]:
        out.append(f"| {m['muscle']} | {f(m['current_mA'], 0)} mA | {m['pulses']} | {f(m['stimulated_s'], 1)} s | "
                   f"{f(m['fitness_at_end'], 3)} |")
    return out


def table_work_rate(runs):
    s = runs.session("work-rate", "examples/work_rate.toml")
    t = s["test_t"]
    wrt = s["test_wrt_runs"]
    iso = s.get("isotonic", {})

    def cell(w, key, digits, unit=""):
        v = w.get(key)
        return "never" if v is None else f"{f(v, digits)}{unit}"

    head = "| | " + " | ".join(f"λ = {w['forgetting_factor']}" for w in wrt) + " | thesis |"
    out = [head, "|---|" + "---|" * (len(wrt) + 1)]
    out.append("| b̂ within 10 % of its final value from | " +
               " | ".join(cell(w, "gain_estimate_settled_s", 1, " s") for w in wrt) + " | within 50 s (λ = 0.95) |")
    out.append("| final b̂ [N m/µs] | " + " | ".join(f(w["final_gain_Nm_per_us"], 4) for w in wrt) + " | |")
    out.append("| rms error against H_r r, after settling [W] | " +
               " | ".join(cell(w, "tracking_rms_error_W", 2) for w in wrt) + " | \"meets the specification closely\" |")
    out.append("| pulse width min … max, stimulating [µs] | " +
               " | ".join(f"{f(w['pulse_width_us']['min'], 0)} … {f(w['pulse_width_us']['max'], 0)}" for w in wrt) +
               " | smooth |")
    out.append("| largest change between stimulated revolutions [µs] | " +
               " | ".join(f(w["max_pulse_width_change_us"], 1) for w in wrt) + " | |")
    out.append("| pulse width, first / last 10.2 W plateau [µs] | " +
               " | ".join(f"{f(w['fatigue']['pulse_width_first_plateau_us'], 0)} / "
                          f"{f(w['fatigue']['pulse_width_last_plateau_us'], 0)}" for w in wrt) + " | rises (fatigue) |")
    out.append("| work rate, first / last plateau [W] | " +
               " | ".join(f"{f(w['fatigue']['work_rate_first_plateau_W'], 2)} / "
                          f"{f(w['fatigue']['work_rate_last_plateau_W'], 2)}" for w in wrt) + " | 10.2 |")
    out.append("| smallest work rate, isokinetic (rider, true) [W] | " +
               " | ".join(cell(w, "min_work_rate_W", 2) for w in wrt) + " | 0 |")
    out.append("| 0 W plateaus, mean rider power true / estimated (worst plateau) [W] | " +
               " | ".join(f"{cell(w, 'zero_plateau_work_rate_W', 3)} / {cell(w, 'zero_plateau_work_rate_estimated_W', 2)}"
                          for w in wrt) + " | 0 |")
    out.append("| revolutions with the stimulation off (W_r = 0) | " +
               " | ".join(str(w["off_revolutions"]) for w in wrt) + " | |")
    thr = "none" if t["threshold_us"] is None else f(t["threshold_us"], 0)
    out.append("")
    out.append(f"Test T: threshold {thr} µs, the rider's {f(t['threshold_us_true'], 1)} µs (thesis subject: 100 µs). "
               f"Test P: passive torque {f(s['test_p']['passive_torque_mean_Nm'], 3)} N m on average "
               f"({f(s['test_p']['passive_power_W'], 2)} W at 40 rpm). "
               + (f"Isotonic, smallest resistance: the rider still delivers {f(iso['min_work_rate_W'], 2)} W."
                  if iso else ""))
    return out


def table_ilc_full_pass(runs):
    """The full-pass condition (at 2013 §2.2, footnote 3) and what the virtual foot does."""
    out = ["| λ | γ (5) | Δ | δ_y bound (P, Q) | min_k r(k) − c(k+1) − δ_k | δ_y measured | condition (bound, record) "
           "| first full stride | full from stride |",
           "|---|---|---|---|---|---|---|---|---|"]
    for lam in ("0.1", "0.6", "1.7", "3.0"):
        d = runs.session("drop-foot-ilc", "examples/drop_foot.toml", "--lambda", lam)
        c = d["full_pass_condition"]
        verdict = ", ".join("holds" if c[k] else "fails" for k in ("holds_by_bound", "holds_by_record"))
        first, full_from = d["first_full_stride"], d["full_from_stride"]
        out.append(f"| {lam} | {f(c['gamma'], 3)} | {f(c['Delta'], 3)} | {f(c['delta_y_bound_fall'], 3)} | "
                   f"{f(c['margin_after_fall'], 3)} | {f(c['delta_y_record_fall'], 3)} | {verdict} | {first if first else 'never'} | "
                   f"{full_from if full_from else 'not at the end'} |")
    return out


def table_motor_assisted_trike(runs):
    """Motor-assisted trike (thesis §4.4.2, Figs. 4.9 and 4.11): the plateaus of the power phase."""
    d = runs.session("motor-assisted-trike", "examples/motor_assisted_trike.toml")
    c = d["cadence"]
    out = ["| from … to [s] | load | W_r [W] | rider, mean [W] | rider, rms error [W] | motor [W] | pulse width [µs] |",
           "|---|---|---|---|---|---|---|"]
    for p in d["rider_power"]["plateaus"]:
        out.append(f"| {f(p['from_s'], 0)} … {f(p['to_s'], 0)} | × {f(p['resistance_factor'], 1)} | {f(p['reference_W'], 1)} | "
                   f"{f(p['mean_W'], 2)} | {f(p['rms_error_W'], 2)} | {f(p['motor_power_W'], 2)} | {f(p['pulse_width_us'], 0)} |")
    out.append("")
    out.append(f"Cadence (power phase): mean {f(c['mean_rpm'], 2)} rpm against {f(c['reference_rpm'], 0)} rpm, "
               f"rms error {f(c['rms_error_rpm'], 3)} rpm, worst {f(c['max_abs_error_rpm'], 2)} rpm. "
               f"Rider power rms error over the settled revolutions {f(d['rider_power']['rms_error_W'], 2)} W; "
               f"motor {f(d['motor_power_W'], 2)} W on average; final b̂ {f(d['power_loop']['final_gain_Nm_per_us'], 4)} N m/µs.")
    if "throttle" in d:
        out.append("")
        out.append("| throttle [µs] | rider [W] | motor [W] | cadence [rpm] |")
        out.append("|---|---|---|---|")
        for s in d["throttle"]["settings"]:
            out.append(f"| {f(s['pulse_width_us'], 0)} | {f(s['rider_power_W'], 2)} | {f(s['motor_power_W'], 2)} | "
                       f"{f(s['cadence_mean_rpm'], 2)} |")
    return out


def table_motor_cadence_test_c(runs):
    """Motor cadence Test C (thesis §5.7, Fig. 5.26): the built-in controller, the customised
    one without and with the plug-in, on the same quadriceps stimulation."""
    d = runs.session("motor-cadence", "examples/motor_cadence.toml")
    c = d["test_c"]
    rows = [("`cadence_variation_rpm` (peak to peak)", "cadence_variation_rpm"),
            ("`cadence_amplitude_rpm` (half the peak to peak)", "cadence_amplitude_rpm"),
            ("`periodic_variation_rpm` (period-averaged)", "periodic_variation_rpm")]
    out = ["| | built-in | customised, feedback only | with the plug-in |", "|---|---|---|---|"]
    for label, key in rows:
        v = c[key]
        out.append(f"| {label} | {f(v['builtin'], 2)} | {f(v['feedback_only'], 2)} | **{f(v['with_repetitive'], 2)}** |")
    out.append("")
    out.append(f"Disturbance {f(c['disturbance_torque_Nm'], 2)} N m peak to peak; non-periodic part "
               f"{f(c['nonperiodic_std_rpm'], 2)} rpm (standard deviation about the period mean); after the raise "
               f"{f(c['with_repetitive_after_raise_rpm'], 2)} rpm peak to peak; periods to 10 %: measured "
               f"{c['periods_to_10pct_measured']}, designed {d['design']['repetitive']['periods_to_10pct']}.")
    return out


TABLES = {
    "motor-cadence-test-c": (["docs/ergometer-control.md"], table_motor_cadence_test_c),
    "work-rate": (["docs/work-rate.md"], table_work_rate),
    "motor-assisted-trike": (["docs/motor-assisted-trike.md"], table_motor_assisted_trike),
    "isotonic-summary": (["README.md"], table_isotonic_summary),
    "reproduced": (["README.md"], table_reproduced),
    "isotonic-results": (["docs/sessions.md"], table_isotonic_results),
    "design-examples": (["docs/design.md"], table_design_examples),
    "pattern-finding": (["docs/trike-procedures.md"], table_pattern_finding),
    "latency-sweep": (["docs/trike-procedures.md"], table_latency_sweep),
    "strength-training": (["docs/trike-procedures.md"], table_strength_training),
    "ilc-full-pass": (["docs/ilc.md"], table_ilc_full_pass),
}


def region_pattern(name):
    return re.compile(r"(<!-- results:" + re.escape(name) + r" -->\n)(.*?)(<!-- /results:" + re.escape(name) + r" -->)",
                      re.DOTALL)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fesctl", default=os.path.join(ROOT, "build/apps/fesctl/fesctl"))
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="fail when a committed table differs")
    mode.add_argument("--write", action="store_true", help="replace the marked regions in the files")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        runs = Runs(os.path.abspath(a.fesctl), tmp)
        tables = {name: "\n".join(render(runs)) + "\n" for name, (_, render) in TABLES.items()}
    failed = False
    for name, (files, _) in TABLES.items():
        if not (a.check or a.write):
            print(f"<!-- results:{name} -->\n{tables[name]}<!-- /results:{name} -->\n")
            continue
        for rel in files:
            path = os.path.join(ROOT, rel)
            text = open(path, encoding="utf-8").read()
            match = region_pattern(name).search(text)
            if not match:
                print(f"{rel}: no region <!-- results:{name} --> ... <!-- /results:{name} -->")
                failed = True
                continue
            if a.write:
                text = text[:match.start(2)] + tables[name] + text[match.end(2):]
                open(path, "w", encoding="utf-8").write(text)
            elif match.group(2) != tables[name]:
                failed = True
                print(f"{rel}: table '{name}' differs from what fesctl computes "
                      f"(regenerate: scripts/result-tables.py --write):")
                sys.stdout.writelines(difflib.unified_diff(match.group(2).splitlines(True), tables[name].splitlines(True),
                                                           f"{rel} (committed)", "computed"))
    if a.check and not failed:
        print("result tables: every table is what fesctl computes")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
