#!/usr/bin/python3
# The virtual knee's two calibrations (docs/knee.md, "Two calibrations"); needs Debian's
# numpy/scipy (/usr/bin/python3) and a built fesctl:
#   /usr/bin/python3 scripts/knee_calibration.py build/apps/fesctl/fesctl
# 1. Which low-extension plants keep C1 and C3 stable and make C2 unstable: the designs of
#    examples/design/knee_c*.toml (on model (14)) closed around a second-order plant q^-2 K/A
#    whose poles have natural frequency wn3/wn7 times (14)'s and damping zeta3, for gain
#    ratios K/K_14 from 1 to 20; printed: the largest ratio up to which each loop is stable.
# 2. The continuous-time fit of the "IFAC2000-steady" parameters (knee_model.hpp equations,
#    linearised: k = d(load)/dphi - M r G'/phi_full, c = d_0 + d_e E + M r G/v_max,
#    gain = M G r'(u)/(k phi_full)): at Theta 0.7 equilibrium at 150 us, omega_n, zeta and gain
#    of (14); at 0.3 gain ratio 5.0, omega_n 0.8 x, zeta 0.80; real poles at 0.85; positive
#    stiffness over [0, 1]; Theta(500 us) >= 0.95.
import json, subprocess, sys
import numpy as np
from scipy.optimize import brentq, least_squares

fesctl = sys.argv[1] if len(sys.argv) > 1 else "build/apps/fesctl/fesctl"
Ts = 0.1
g14 = 0.0005534 / (1 - 1.21 + 0.41)
ctl = {c: json.loads(subprocess.run([fesctl, "design", "examples/design/knee_c%d.toml" % c, "--json"],
                                    capture_output=True, check=True, text=True).stdout) for c in (1, 2, 3)}
z14 = np.roots([1, -1.21, 0.41]); s14 = np.log(z14[0]) / Ts; wn14 = abs(s14); ze14 = -s14.real / wn14

def stable(c, ratio, wnr, zeta):
    wn = wn14 * wnr; s = -zeta * wn + 1j * wn * np.sqrt(1 - zeta ** 2); z = np.exp(s * Ts)
    A = np.real(np.poly([z, np.conj(z)])); K = ratio * g14 * np.sum(A)
    P = np.polyadd(np.convolve(A, ctl[c]["R"]), np.concatenate([[0, 0], K * np.array(ctl[c]["S"])]))
    return np.max(np.abs(np.roots(P))) < 1

def max_ratio(c, wnr, zeta):
    m = 1.0
    for r in np.linspace(1, 20, 381):
        if not stable(c, r, wnr, zeta): break
        m = r
    return m

print("model (14): omega_n %.3f rad/s, zeta %.3f" % (wn14, ze14))
print("wn3/wn7 zeta3 | largest stable gain ratio: C1 C2 C3")
for wnr in (1.0, 0.8, 0.6, 0.46):
    for zeta in (0.8, 0.7, 0.55):
        print("  %.2f   %.2f | %5.2f %5.2f %5.2f" % (wnr, zeta, max_ratio(1, wnr, zeta), max_ratio(2, wnr, zeta),
                                                  max_ratio(3, wnr, zeta)))
I=60.0; phif=np.deg2rad(100.0); toe=300.0
wn7=5.568; z7=0.801; g7=0.002767
def unpack(x):
    J,mgl,ke,lam,d0,de,M,qthr,qsat,th0,w,vmax=x
    return dict(J=J,mgl=mgl,ke=ke,lam=lam,d0=d0,de=de,M=M,qthr=qthr,qsat=qsat,th0=th0,w=w,vmax=vmax)
def sp(x): z=x/toe; return x if z>30 else toe*np.log1p(np.exp(z))
def sig(x): return 1/(1+np.exp(-x/toe))
def r(p,u): return 1-np.exp(-sp(I*u-p['qthr'])/p['qsat'])
def dr(p,u): return np.exp(-sp(I*u-p['qthr'])/p['qsat'])*sig(I*u-p['qthr'])*I/p['qsat']
def G(p,th): return np.exp(-((th-p['th0'])/p['w'])**2)
def dG(p,th): return -2*(th-p['th0'])/p['w']**2*G(p,th)
def E(p,phi): return np.exp(p['lam']*(phi-phif))
def load(p,th):
    phi=th*phif; return p['mgl']*np.sin(phi)+p['ke']*(E(p,phi)-E(p,0))
def dload(p,th):
    phi=th*phif; return p['mgl']*np.cos(phi)+p['ke']*p['lam']*E(p,phi)
def r_needed(p,th): return load(p,th)/(p['M']*G(p,th))
def u_of_r(p,rr):
    if rr<=0 or rr>=1: return np.nan
    s=-p['qsat']*np.log1p(-rr); z=s/toe
    q=s if z>30 else toe*np.log(np.expm1(z))
    return (q+p['qthr'])/I
def lin(p,th):
    rr=r_needed(p,th); u=u_of_r(p,rr)
    k=dload(p,th)-p['M']*rr*dG(p,th)/phif
    c=p['d0']+p['de']*E(p,th*phif)+p['M']*rr*G(p,th)/p['vmax']
    gain=p['M']*G(p,th)*dr(p,u)/(k*phif) if np.isfinite(u) else np.nan
    wn=np.sqrt(max(k,1e-9)/p['J']); z=c/(2*np.sqrt(max(k,1e-9)*p['J']))
    return u,k,c,gain,wn,z
def theta_at(p,u):
    rr=r(p,u); f=lambda th: p['M']*rr*G(p,th)-load(p,th)
    ths=np.linspace(0.0,1.0,201); v=[f(t) for t in ths]
    for i in range(200):
        if v[i]>=0 and v[i+1]<0: return brentq(f,ths[i],ths[i+1])
    return 1.0 if v[-1]>=0 else 0.0
def residuals(x, ratio, wnr, z3, th500):
    p = unpack(x)
    u7, k7, c7, g7_, wn7_, z7_ = lin(p, 0.7); u3, k3, c3, g3, wn3, z3_ = lin(p, 0.3)
    z85 = lin(p, 0.85)[5]
    if not (np.isfinite(u7) and np.isfinite(u3) and np.isfinite(z85)): return np.full(10, 1e3)
    ths = np.linspace(0.02, 0.98, 49); kk = np.array([lin(p, t)[1] for t in ths])
    rn = np.array([r_needed(p, t) for t in ths])
    return np.array([(u7 - 150) / 5, (wn7_ - wn7) / 0.05, (z7_ - z7) / 0.01, np.log(g7_ / g7) / 0.01,
                     np.log(g3 / g7_ / ratio) / 0.02, (wn3 / wn7_ - wnr) / 0.02, (z3_ - z3) / 0.02,
                     max(0, th500 - theta_at(p, 500.0)) / 0.01,
                     np.sum(np.minimum(kk, 0.5) - 0.5) + 100 * max(0, np.max(rn) - 0.999),
                     max(0, 1.05 - z85) / 0.02])

# J, mgl, k_e, lambda, d_0, d_e, M_max, q_thr, q_sat, Theta_opt, w, v_max; start: "IFAC2000"
x0 = [0.40, 8.80, 0.1176, 6.092, 0.10, 38.11, 36.71, 1965, 21908, 0.5, 0.45, 4.364]
lo = [0.2, 3, 0, 0, 0, 0, 5, 0, 500, -0.45, 0.1, 0.5]
hi = [1.0, 15, 50, 20, 5, 200, 200, 10000, 60000, 1.2, 2.0, 50]
p0 = unpack(x0)
print("IFAC2000 (continuous): Theta 0.3 / 0.7: u, k, c, gain, omega_n, zeta")
for th in (0.3, 0.7): print("   ", th, ["%.4g" % v for v in lin(p0, th)])
s = least_squares(residuals, x0, bounds=(lo, hi), args=(5.0, 0.8, 0.8, 0.95), max_nfev=3000)
p = unpack(s.x)
print("IFAC2000-steady fit: cost %.2g" % s.cost, [float("%.5g" % v) for v in s.x],
      "Theta(500 us) %.3f" % theta_at(p, 500.0))
for th in (0.3, 0.5, 0.7, 0.85): print("   ", th, ["%.4g" % v for v in lin(p, th)])
