"""fesctl.design of the M1 LQG spec (examples/design/m1_cadence_lqg.toml), from the file and from a dict,
against `fesctl design --json`; Rst.step in a loop with the plant against the closed loop's polynomial
simulation (two methods); S + T = 1 ((2.9) + (2.11))."""

import tomllib

import numpy as np
import pytest

import fesctl
from conftest import without_header

M1 = "examples/design/m1_cadence_lqg.toml"
REPETITIVE = "examples/design/motor_cadence_repetitive.toml"


@pytest.fixture(scope="module")
def m1_doc(cli):
    return cli("design", M1, "--json", "--at", 5.24, "--plant-gain", 5)


@pytest.fixture(scope="module")
def m1(root):
    return fesctl.design(root / M1)


def test_design_matches_the_command_line(m1, m1_doc):
    assert m1.R.tolist() == m1_doc["R"]
    assert m1.S.tolist() == m1_doc["S"]
    assert m1.T.tolist() == m1_doc["T"]
    assert [[p.real, p.imag] for p in m1.closed_loop_poles] == m1_doc["closed_loop_poles"]
    assert m1.margins == m1_doc["margins"]
    assert m1.stable == m1_doc["stable"]
    assert m1.method == "lqg"
    assert m1.repetitive is None and "repetitive" not in m1_doc
    assert m1.to_dict(at=[5.24], plant_gains=[5]) == without_header(m1_doc)


def test_design_from_a_dict_equals_the_file(root, m1, m1_doc):
    with open(root / M1, "rb") as f:
        spec = tomllib.load(f)
    d = fesctl.design(spec)
    assert d.to_dict(at=[5.24], plant_gains=[5]) == without_header(m1_doc)
    spec["controller"]["rho"] = 1.0
    assert fesctl.design(spec).R.tolist() != m1.R.tolist()


def test_at_gives_the_command_lines_magnitudes_and_s_plus_t_is_one(m1, m1_doc):
    S, T, W = m1.at(np.array([5.24]))
    at = m1_doc["at"][0]
    assert (abs(S[0]), abs(T[0]), abs(W[0])) == (at["S"], at["T"], at["W"])
    w = np.linspace(0.01, np.pi / m1.Ts, 200)
    S, T, _ = m1.at(w)
    np.testing.assert_allclose(S + T, 1.0, atol=1e-9)


def test_repetitive_matches_the_command_line(cli, root):
    d = fesctl.design(root / REPETITIVE)
    doc = cli("design", REPETITIVE, "--json")
    assert d.repetitive == doc["repetitive"]
    assert d.margins == doc["margins"]


def test_rst_in_the_loop_equals_the_closed_loop_response(m1):
    # Method 1: the run-time controller (2.76)-(2.77) against the plant's difference equation
    # y(k) = 0.985 y(k-1) + 0.0035 u(k-3), around the operating point y0 = 40 rpm (u0 = y0 / dc gain) so the
    # actuator limits [0, 500] us are not reached; a reference step of 1 rpm.
    # Method 2: the closed loop T_r = q^-3 B T / (A R + q^-3 B S) simulated as polynomials (reference_step).
    n = 300
    y0 = 40.0
    u0 = y0 / m1.plant.dc_gain
    rst = fesctl.Rst(m1)
    rst.reset(u0, y0, y0)
    u = [u0] * 3
    y = [y0]
    for k in range(n):
        u.append(rst.step(y0 + 1.0, y[-1]))
        y.append(0.985 * y[-1] + 0.0035 * u[-3])  # u[-3] = u(k-2): y(k+1) uses u(k+1-3)
    assert rst.saturation_count == 0
    np.testing.assert_allclose(np.array(y[:n]) - y0, m1.reference_step(n), atol=1e-9)


def test_bad_spec_names_the_key(root):
    with open(root / M1, "rb") as f:
        spec = tomllib.load(f)
    spec["controller"]["rho"] = "big"
    with pytest.raises(ValueError, match="controller.rho"):
        fesctl.design(spec)
    spec["controller"]["rho"] = 0.1
    spec["controller"]["bogus"] = 1
    with pytest.raises(ValueError, match="bogus"):
        fesctl.design(spec)
    with pytest.raises(ValueError, match="missing.toml|cannot"):
        fesctl.design("missing.toml")
