#!/usr/bin/python3
"""What a first-order model identified at 20 ms sees of (5.34) through each cadence signal.

Independent of fesctl (numpy/scipy, /usr/bin/python3): a noise-free first-order plant with
(5.34)'s pole (time constant 25.6 ms, DC gain 0.593 rpm/%, three-sample delay) driven by a
PRBS-like duty cycle (levels held >= 50 samples), seen
  - directly (the crank's cadence at 20 ms),
  - through a first-order signal filter of 2 or 10 ms (the device's smoothing) and the
    0.5 rpm count,
  - through the crank EKF's cadence: a linear Kalman filter on [w rpm, phi deg] with the
    thesis's R_w = 0.1 rpm^2 per 5 ms step, R_v = 1 rpm^2 (every 4th step) and 1.6^2 deg^2
    (every step) - the k_omega and moment states are left out (constant here).
Each is fitted by b q^-3 / (1 + a q^-1) (output error). Prints the EKF's own step response
and the fitted (b, pole) per signal (docs/ergometer-control.md quotes them).
"""
import numpy as np
from scipy.optimize import least_squares

H = 0.005  # EKF step t_k
F = np.array([[1.0, 0.0], [6.0 * H, 1.0]])  # phi += 6 deg/s per rpm * t_k * w
Q = np.diag([0.1, 0.0])
H_SERIAL, R_SERIAL = np.eye(2), np.diag([1.0, 1.6**2])
H_ANGLE, R_ANGLE = np.array([[0.0, 1.0]]), np.array([[1.6**2]])


def periodic_gains():
    P = np.diag([1e3, 1e6])
    gains = []
    for step in range(40000):
        H_, R_ = (H_SERIAL, R_SERIAL) if step % 4 == 0 else (H_ANGLE, R_ANGLE)
        K = P @ H_.T @ np.linalg.inv(H_ @ P @ H_.T + R_)
        P = (np.eye(2) - K @ H_) @ P
        if step >= 40000 - 4:
            gains.append(K.copy())
        P = F @ P @ F.T + Q
    return gains


GAINS = periodic_gains()


def ekf(w_true):
    x, phi, out = np.zeros(2), 0.0, []
    for step, w in enumerate(w_true):
        serial = step % 4 == 0
        y = np.array([w, phi]) if serial else np.array([phi])
        x = x + GAINS[step % 4] @ (y - (H_SERIAL if serial else H_ANGLE) @ x)
        out.append(x[0])
        x = F @ x
        phi += 6.0 * H * w
    return np.array(out)


def first_order(x, tau_s):
    a, y, out = np.exp(-H / tau_s), 0.0, []
    for v in x:
        y = a * y + (1.0 - a) * v
        out.append(y)
    return np.array(out)


rng = np.random.default_rng(1)
u = []
while len(u) < 2000:
    u += [rng.choice([-10.0, 10.0])] * int(50 + rng.integers(0, 50))
u = np.array(u[:2000])
u_delayed = np.concatenate([np.zeros(3), u])[: len(u)]
crank = first_order(np.repeat(0.593 * u_delayed, 4), -0.02 / np.log(0.4576))  # 5 ms resolution


def fit(y20):
    def residual(th):
        b, a1 = th
        ys = np.zeros_like(y20)
        for k in range(1, len(y20)):
            ys[k] = a1 * ys[k - 1] + b * u_delayed[k]
        return (ys - y20)[50:]

    b, pole = least_squares(residual, [0.3, 0.5]).x
    return f"b0 {b:.4f}, pole {pole:.4f}"


step = ekf(np.ones(400))[::4]
print("EKF cadence step response at 20 ms:", " ".join(f"{v:.3f}" for v in step[:8]),
      f"(error ratio per sample {(1 - step[3]) / (1 - step[2]):.3f})")
print("(5.34) itself:                        b0 0.3217, pole 0.4576")
print("crank cadence:                       ", fit(crank[3::4]))
for tau in (0.002, 0.010):
    y = first_order(crank, tau)[3::4]
    print(f"device count, {tau * 1e3:.0f} ms smoothing:        ", fit(np.round(y / 0.5) * 0.5))
print("EKF cadence:                         ", fit(ekf(crank)[3::4]))
