"""fesctl.Model against `fesctl model info|step|margins --json` (same inputs, identical numbers) and
against an independent evaluation of G(e^{jwTs}) with numpy."""

import sys
import types

import numpy as np
import pytest

import fesctl

# M1 of at 2002 Tabelle 2: 0.0035 q^-3 / (1 - 0.985 q^-1), Ts = 50 ms.
NUM, DEN, NK, TS = [0.0035], [1.0, -0.985], 3, 0.05


def model_args(num, den, nk, Ts):
    return ["--num", " ".join(map(str, num)), "--den", " ".join(map(str, den)), "--nk", nk, "--Ts", Ts]


def test_info_matches_the_command_line(cli):
    G = fesctl.Model(NUM, DEN, NK, TS)
    doc = cli("model", "info", *model_args(NUM, DEN, NK, TS), "--json")
    assert G.dc_gain == doc["dc_gain"]
    assert list(G.num) == doc["num"] and list(G.den) == doc["den"]
    assert [complex(p) for p in G.poles] == [complex(p["re"], p["im"]) for p in doc["poles"]]
    assert len(G.zeros) == len(doc["zeros"]) == 0
    info = G.step_info()
    for key in ("rise_time_s", "settling_time_s", "overshoot_pct", "undershoot_pct", "peak", "peak_time_s"):
        assert info[key] == doc[key], key


def test_step_matches_the_command_line(cli):
    G = fesctl.Model(NUM, DEN, NK, TS)
    doc = cli("model", "step", *model_args(NUM, DEN, NK, TS), "--samples", 120, "--json")
    y = G.step(120)
    assert y.tolist() == doc["y"]
    # The array owns the C++ samples (handed over, not copied).
    assert not y.flags.owndata


def test_margins_match_the_command_line(cli):
    L = fesctl.Model([0.2], [1.0, -0.9], 3, 0.05)
    doc = cli("model", "margins", *model_args([0.2], [1.0, -0.9], 3, 0.05), "--json")
    m = L.margins()
    assert set(m) == {"gain", "w_phase_crossover_rad_s", "phase_deg", "w_gain_crossover_rad_s", "delay_s",
                      "max_sensitivity", "w_max_sensitivity_rad_s", "gain_lower", "gain_upper",
                      "open_loop_unstable_poles"}
    assert m == {k: doc[k] for k in m}


def test_frequency_response_equals_the_polynomial_quotient():
    # Independent: e^{-j w Ts nk} B(e^{-j w Ts}) / A(e^{-j w Ts}) evaluated with numpy.
    G = fesctl.Model([0.5, 0.2], [1.0, -1.2, 0.5], 2, 0.1)
    w = np.linspace(0.0, np.pi / 0.1, 50)
    zi = np.exp(-1j * w * 0.1)
    expected = zi**2 * np.polyval([0.2, 0.5], zi) / np.polyval([0.5, -1.2, 1.0], zi)
    np.testing.assert_allclose(G.frequency_response(w), expected, rtol=1e-12, atol=0)


def test_bad_values_raise_value_error_naming_them():
    with pytest.raises(ValueError, match="Ts"):
        fesctl.Model(NUM, DEN, NK, -0.05)
    with pytest.raises(ValueError, match="nk"):
        fesctl.Model(NUM, DEN, -1, TS)
    with pytest.raises(ValueError):
        fesctl.Model(NUM, [0.0, 1.0], NK, TS)
    with pytest.raises(ValueError, match="1-D"):
        fesctl.Model([[0.1]], DEN, NK, TS)


class _StandInTransferFunction:
    """python-control's TransferFunction as far as to_control/from_control use it: num[0][0], den[0][0]
    (highest power of z first) and dt. Debian packages no python-control, so without it this stand-in
    checks the conversion's convention; the frequency responses below are evaluated independently."""

    def __init__(self, num, den, dt):
        self.num, self.den, self.dt = [[np.asarray(num)]], [[np.asarray(den)]], dt


@pytest.fixture
def control_module(monkeypatch):
    try:
        import control  # noqa: F401

        return control
    except ImportError:
        stand_in = types.ModuleType("control")
        stand_in.TransferFunction = _StandInTransferFunction
        monkeypatch.setitem(sys.modules, "control", stand_in)
        return stand_in


@pytest.mark.parametrize("num,den,nk", [([0.0035], [1.0, -0.985], 3), ([0.5, 0.2, 0.1], [1.0, -0.3], 0),
                                        ([1.0494, -1.0174], [1.0, -0.9816], 10)])
def test_control_round_trip_keeps_the_frequency_response(control_module, num, den, nk):
    G = fesctl.Model(num, den, nk, 0.02)
    tf = G.to_control()
    assert tf.dt == 0.02
    w = np.linspace(0.1, np.pi / 0.02, 20)
    z = np.exp(1j * w * 0.02)
    # G(z) = num(z)/den(z), highest power of z first: python-control's convention.
    from_tf = np.polyval(tf.num[0][0], z) / np.polyval(tf.den[0][0], z)
    np.testing.assert_allclose(from_tf, G.frequency_response(w), rtol=1e-10)
    back = fesctl.Model.from_control(tf)
    assert back.nk == nk and back.num.tolist() == num and back.den.tolist() == den


def test_from_control_refuses_continuous_and_improper(control_module):
    with pytest.raises(ValueError, match="dt"):
        fesctl.Model.from_control(_StandInTransferFunction([1.0], [1.0, 1.0], 0))
    with pytest.raises(ValueError, match="improper"):
        fesctl.Model.from_control(_StandInTransferFunction([1.0, 0.0, 0.0], [1.0, -0.5], 0.1))
