"""fesctl.simulate_cycling against `fesctl simulate cycling --out` (same subject, seed, input)."""

import numpy as np
import pytest

import fesctl

COLUMNS = ["t_s", "crank_angle_rad", "cadence_rpm", "true_cadence_rpm", "pulse_width_us", "resistance_Nms",
           "active_torque_Nm", "trainer_power_W"]
# The CSV's printed decimals per column (plants/cycling_run.cpp: %.3f,%.6f,%.4f,%.4f,%.3f,%.6g,%.5f,%.5f).
PRINTED_TOLERANCE = [5e-4, 5e-6, 5e-5, 5e-5, 5e-4, 5e-6, 5e-6, 5e-6]


def test_constant_pulse_width_matches_the_command_line(cli, tmp_path):
    out = tmp_path / "run.csv"
    doc = cli("simulate", "cycling", "--subject", "S2", "--duration-s", 10, "--pulse-width-us", 300, "--seed", 3,
              "--resistance-schedule", "0:0.9,5:1.2", "--out", out, "--json")
    run = fesctl.simulate_cycling(300.0, subject="S2", duration_s=10, seed=3, resistance="0:0.9,5:1.2")
    assert list(run) == COLUMNS
    assert len(run["t_s"]) == doc["samples"] == 200
    assert float(np.mean(run["true_cadence_rpm"])) == pytest.approx(doc["mean_cadence_rpm"], rel=1e-12)
    assert run["cadence_rpm"][-1] == doc["final_cadence_rpm"]
    written = np.loadtxt(out, delimiter=",", skiprows=1)
    for i, (name, tol) in enumerate(zip(COLUMNS, PRINTED_TOLERANCE)):
        np.testing.assert_allclose(run[name], written[:, i], atol=tol, rtol=1e-6, err_msg=name)


def test_prbs_input_and_bad_lengths():
    u = fesctl.prbs(samples=100, hold_samples=10, mean=300.0, amplitude=50.0)
    run = fesctl.simulate_cycling(u, duration_s=5.0)
    assert run["pulse_width_us"].tolist() == u.tolist()
    with pytest.raises(ValueError, match="pulse_width_us has 50 samples"):
        fesctl.simulate_cycling(u[:50], duration_s=5.0)
    with pytest.raises(ValueError, match="subject|S9"):
        fesctl.simulate_cycling(300.0, subject="S9", duration_s=1.0)
