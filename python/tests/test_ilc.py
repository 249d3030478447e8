"""fesctl.ilc.analyze against `fesctl ilc analyze --json` (seed 001 model (7)); the learner with the model
inverse L = P^-1 against numpy: one full pass learns the profile that produced the reference ((6), gamma = 0)."""

import numpy as np

import fesctl
from conftest import without_header

# Seel/Schauer/Raisch 2013 (7): G = q^-10 (1.0494 - 1.0174 q^-1) / (1 - 0.9816 q^-1), Ts = 20 ms.
G = fesctl.Model([1.0494, -1.0174], [1.0, -0.9816], 10, 0.02)


def test_analyze_matches_the_command_line(cli):
    doc = cli("ilc", "analyze", "--num", "1.0494 -1.0174", "--den", "1 -0.9816", "--nk", 10, "--Ts", 0.02,
              "--phase-lead", 10, "--pass-length", 50, "--l1", 0.9, "--l2", -0.01, "--json")
    result = fesctl.ilc.analyze(G, pass_length=50, phase_lead=10, l1=0.9, l2=-0.01)
    assert result == without_header(doc)
    assert result["gamma"][0] == 1.0  # lambda = 0: ||I||_1


def test_learner_with_the_model_inverse_learns_in_one_pass():
    n = 30
    P = fesctl.ilc.lifted_matrix(G, n)
    assert P.shape == (n, n)
    L = np.linalg.inv(P)  # independent of the C++ model_inverse
    u_true = 0.5 + 0.3 * np.sin(np.linspace(0, np.pi, n))
    reference = P @ u_true
    first = np.full(n, 0.2)
    learner = fesctl.ilc.Learner(L, np.eye(n), reference, first)
    learner.learn(P @ learner.profile)  # a full pass: n_j = n_bar
    np.testing.assert_allclose(learner.profile, u_true, atol=1e-9)
    assert learner.last_pass_length == n
    assert fesctl.ilc.convergence_gamma(P, L) < 1e-9
    learner.learn((P @ learner.profile)[:10])  # a shorter pass: only the first 10 samples measured
    assert learner.last_pass_length == 10
    np.testing.assert_allclose(learner.profile, u_true, atol=1e-9)
