#!/usr/bin/env python3
"""The M1 LQG cadence controller (Schauer et al., at 2002 Tabelle 2; thesis §6.3) from a dict, its margins
(2.16)-(2.20), the loop simulated with the run-time controller (2.76)-(2.77), and |S|, |T|, |W|
((2.9)-(2.11)) plotted with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/m1_lqg.py --out m1_lqg.png

The same design as `fesctl design examples/design/m1_cadence_lqg.toml --json --at 5.24`.
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")  # headless: writes a file, needs no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fesctl  # noqa: E402

SPEC = {
    "description": "LQG cadence controller for trike model M1 (at 2002 Tabelle 2)",
    "plant": {"num": [0.0035], "den": [1.0, -0.985], "nk": 3, "Ts_s": 0.05,
              "disturbance": ["integrator", {"sinusoid_rad_s": 5.24}]},
    "controller": {"method": "lqg", "rho": 0.1, "Rd": "integrator", "Sd": {"sinusoid_rad_s": 5.24},
                   "observer_rise_time_s": 1.0, "reference_rise_time_s": 2.0, "u_min": 0.0, "u_max": 500.0},
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="m1_lqg.png", help="figure file (PNG)")
    args = parser.parse_args()

    d = fesctl.design(SPEC)
    m = d.margins
    print(f"R = {d.R.round(5).tolist()}\nS = {d.S.round(3).tolist()}\nT = {d.T.round(3).tolist()}")
    print(f"margins: gain {m['gain']:.3g}, phase {m['phase_deg']:.3g} deg, delay {m['delay_s']:.3g} s, "
          f"max|S| {m['max_sensitivity']:.3g}")
    S, T, W = d.at(np.array([5.24]))
    print(f"at 5.24 rad/s: |S| {abs(S[0]):.4g}  |T| {abs(T[0]):.3g}  |W| {abs(W[0]):.3g}")

    # Reference step 40 -> 50 rpm on the plant's difference equation, with the controller as it runs.
    rst, y0 = fesctl.Rst(d), 40.0
    u0 = y0 / d.plant.dc_gain
    rst.reset(u0, y0, y0)
    n = int(10.0 / d.Ts)
    u, y = [u0] * 3, [y0]
    for _ in range(n):
        u.append(rst.step(50.0, y[-1]))
        y.append(0.985 * y[-1] + 0.0035 * u[-3])  # y(k+1) = 0.985 y(k) + 0.0035 u(k-2)
    t, y, u = np.arange(n) * d.Ts, np.array(y[:n]), np.array(u[3:])
    rise_s = t[np.argmax(y >= y0 + 9.0)] - t[np.argmax(y >= y0 + 1.0)]
    print(f"reference step 40 -> 50 rpm: 10-90 % rise {rise_s:.2f} s (to the sample), "
          f"pulse width {u.min():.0f}-{u.max():.0f} us, {rst.saturation_count} samples saturated")

    w = np.logspace(-2, np.log10(np.pi / d.Ts), 600)
    S, T, W = d.at(w)
    fig, (ax_f, ax_t) = plt.subplots(2, 1, figsize=(7, 7))
    ax_f.loglog(w, abs(S), label="|S| (2.9)")
    ax_f.loglog(w, abs(T), label="|T| (2.11)")
    ax_f.loglog(w, abs(W), label="|W| (2.10)")
    ax_f.axvline(5.24, color="grey", lw=0.8, ls="--")
    ax_f.set(xlabel="w (rad/s)", ylabel="magnitude", title="M1 LQG: sensitivity functions")
    ax_f.legend()
    ax_t.plot(t, y, label="cadence (rpm)")
    ax_t.plot(t, u / 10, label="pulse width / 10 (us)")
    ax_t.set(xlabel="t (s)", title="reference step 40 -> 50 rpm")
    ax_t.legend()
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
