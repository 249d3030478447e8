#!/usr/bin/python3
"""Golden values of src/design/closed_loop_test.cpp (UnityFeedbackMargins), derived
independently of closed_loop.cpp: L(e^jwTs) on a uniform grid of 2,000,001 frequencies in
(0, pi/Ts], crossings refined by scipy.optimize.brentq, the peak of |S| = |1/(1 + L)| by
minimize_scalar. Needs Debian's python3-numpy and python3-scipy: /usr/bin/python3 this_file."""
import numpy as np
from scipy.optimize import brentq, minimize_scalar
def L(w, b, a, nk, Ts):
    z1 = np.exp(-1j*w*Ts)
    return z1**nk * np.polyval(b[::-1], z1) / np.polyval(a[::-1], z1)
def margins(b, a, nk, Ts, n=2_000_001):
    wn = np.pi/Ts
    w = np.linspace(wn*1e-7, wn, n)
    l = L(w, b, a, nk, Ts)
    f = lambda x: L(x, b, a, nk, Ts)
    gm, wpc = np.inf, None
    im = l.imag
    for i in np.nonzero(np.sign(im[:-1]) != np.sign(im[1:]))[0]:
        x = brentq(lambda x: f(x).imag, w[i], w[i+1], xtol=1e-15)
        if f(x).real < 0 and 1/abs(f(x)) < gm: gm, wpc = 1/abs(f(x)), x
    if l[-1].real < 0 and abs(l[-1].imag) <= 1e-9 * abs(l[-1]) and 1/abs(l[-1]) < gm:
        gm, wpc = 1/abs(l[-1]), wn  # real and negative exactly at the Nyquist frequency
    pm, wgc, dm = np.inf, None, np.inf
    mg = np.abs(l) - 1
    for i in np.nonzero(np.sign(mg[:-1]) != np.sign(mg[1:]))[0]:
        x = brentq(lambda x: abs(f(x)) - 1, w[i], w[i+1], xtol=1e-15)
        p = np.degrees(np.pi + np.angle(f(x)))
        if p > 180: p -= 360
        if p < pm: pm, wgc = p, x
        dm = min(dm, np.mod(np.pi + np.angle(f(x)), 2*np.pi)/x)
    s = np.abs(1/(1+l)); i = np.argmax(s)
    r = minimize_scalar(lambda x: -abs(1/(1+f(x))), bounds=(w[max(i-1,0)], w[min(i+1,n-1)]), method='bounded', options={'xatol':1e-12})
    sm, wsm = (-r.fun, r.x) if -r.fun > s[i] else (s[i], w[i])
    return dict(gain=gm, w_phase_crossover_rad_s=wpc, phase_deg=pm, w_gain_crossover_rad_s=wgc, delay_s=dm, max_sensitivity=sm, w_max_sensitivity_rad_s=wsm)
for name, b, a, nk, Ts in [("A 0.2q^-3/(1-0.9q^-1)", [0.2], [1,-0.9], 3, 0.05), ("M1", [0.0035], [1,-0.985], 3, 0.05), ("C 0.5q^-1/(1-0.5q^-1) Ts=1", [0.5],[1,-0.5],1,1.0)]:
    print(name, {k: (None if v is None else float('%.10g' % v)) for k, v in margins(np.array(b,float), np.array(a,float), nk, Ts).items()})
