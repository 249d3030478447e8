"""fesctl.identify on the DaISy hair-dryer record against `fesctl identify --json` on the same file, and an
ARX estimate against an independent least-squares fit with numpy."""

import os

import numpy as np
import pytest

import fesctl

DRYER = os.environ.get("FESCTL_DRYER_CSV", "/work/shared/data/daisy-dryer/dryer.csv")


@pytest.fixture(scope="module")
def dryer():
    if not os.path.exists(DRYER):
        pytest.skip(f"the DaISy hair-dryer record is not here: {DRYER} (FESCTL_DRYER_CSV)")
    data = np.loadtxt(DRYER, delimiter=",", skiprows=1)
    return data[:, 1].copy(), data[:, 2].copy()  # u (heater voltage), y (outlet temperature); Ts = 0.08 s


CASES = [
    dict(structure="oe", nb=1, nf=2, nk="auto", detrend="mean"),
    dict(structure="arx", na=2, nb=1, nk=3, detrend="mean", validate=0.3),
    dict(structure="armax", na=2, nb=1, nc=1, nk="auto", detrend="linear"),
]


def cli_args(case):
    args = ["identify", DRYER, "--input", "u", "--output", "y", "--json"]
    for key, value in case.items():
        args += [f"--{key}", value]
    return args


@pytest.mark.parametrize("case", CASES, ids=lambda c: c["structure"])
def test_identify_matches_the_command_line(cli, dryer, case):
    u, y = dryer
    r = fesctl.identify(u, y, 0.08, **case)
    doc = cli(*cli_args(case))
    for name in "ABCDF":
        assert getattr(r, name).tolist() == doc[name], name
    assert r.nk == doc["nk"]
    assert r.structure == doc["structure"]
    assert r.orders == doc["orders"]
    assert r.fit_percent == doc["fit_percent"]
    assert r.prediction_fit_percent == doc["prediction_fit_percent"]
    assert r.fit_percent_estimation == doc["fit_percent_estimation"]
    assert r.noise_variance == doc["noise_variance"]
    assert r.parameters == doc["parameters"]
    assert r.covariance.tolist() == doc["covariance"]
    assert r.converged == doc["optimizer"]["converged"]
    assert r.termination == doc["optimizer"]["termination"]
    assert r.std == doc["std"]
    # The CLI reads Ts from the time column (0.08 k), the call is given 0.08.
    assert r.Ts == pytest.approx(doc["Ts_s"], rel=1e-12)
    assert r.model.dc_gain == pytest.approx(doc["dc_gain"], rel=1e-12)


def test_arx_equals_least_squares(dryer):
    # Independent: y(k) = -a1 y(k-1) - a2 y(k-2) + b0 u(k-3) + b1 u(k-4) + e(k), both signals mean-removed,
    # solved by numpy's lstsq over k = 4 .. N-1 (the rows with every regressor measured).
    u, y = dryer
    u0, y0 = u - u.mean(), y - y.mean()
    k = np.arange(4, len(y))
    Phi = np.column_stack([-y0[k - 1], -y0[k - 2], u0[k - 3], u0[k - 4]])
    theta, *_ = np.linalg.lstsq(Phi, y0[k], rcond=None)
    r = fesctl.identify(u, y, 0.08, structure="arx", na=2, nb=1, nk=3, detrend="mean")
    np.testing.assert_allclose(np.concatenate([r.A[1:], r.B]), theta, rtol=1e-9)
    assert r.converged and r.termination == "closed_form"


def test_orders_a_structure_lacks_are_refused(dryer):
    u, y = dryer
    with pytest.raises(ValueError, match="na does not apply to structure oe"):
        fesctl.identify(u, y, 0.08, structure="oe", na=2)
    with pytest.raises(ValueError, match="nk"):
        fesctl.identify(u, y, 0.08, structure="arx", nk="soon")
    with pytest.raises(ValueError, match="has 10 samples but output .y. has 20"):
        fesctl.identify(u[:10], y[:20], 0.08)


def test_prbs_matches_the_command_line(cli, tmp_path):
    out = tmp_path / "prbs.csv"
    cli("prbs", "--samples", 500, "--hold", 10, "--mean", 40, "--amplitude", 10, "--Ts", 0.05, "--out", out, "--json")
    written = np.loadtxt(out, delimiter=",", skiprows=1)[:, 1]
    u = fesctl.prbs(samples=500, hold_samples=10, mean=40.0, amplitude=10.0)
    assert u.tolist() == written.tolist()
    assert set(u.tolist()) == {30.0, 50.0}
