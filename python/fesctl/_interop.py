"""Model <-> python-control TransferFunction.

fesctl writes G(q^-1) = q^-nk B(q^-1)/A(q^-1), coefficients lowest power of q^-1 first
(thesis (2.1)-(2.3)); python-control writes G(z) = num(z)/den(z), coefficients highest power
of z first, with the sample time ``dt``. Multiplying numerator and denominator by z^N,
N = max(nk + deg B, deg A), gives num = [b_0 .. b_nb, 0 * (N - nk - nb)] and
den = [a_0 .. a_na, 0 * (N - na)]; the reverse reads nk = deg den - deg num.
"""

import numpy as np

__all__ = ["to_control", "from_control"]


def _trim_leading_zeros(c):
    c = np.atleast_1d(np.asarray(c, dtype=float)).ravel()
    nonzero = np.flatnonzero(c)
    return c[nonzero[0]:] if nonzero.size else c[-1:]


def _trim_trailing_zeros(c):
    nonzero = np.flatnonzero(c)
    return c[: nonzero[-1] + 1] if nonzero.size else c[:1]


def to_control(self):
    """The model as a python-control ``control.TransferFunction`` in z with dt = Ts (thesis (2.1)).

    Raises ImportError when python-control is not installed.
    """
    import control  # optional: only this method needs it

    B, A = np.asarray(self.num, dtype=float), np.asarray(self.den, dtype=float)
    nb, na = len(B) - 1, len(A) - 1
    N = max(self.nk + nb, na)
    num = np.concatenate([B, np.zeros(N - self.nk - nb)])
    den = np.concatenate([A, np.zeros(N - na)])
    return control.TransferFunction(num, den, self.Ts)


def from_control(cls, tf):
    """Model from a discrete SISO python-control ``TransferFunction`` (dt > 0), the reverse of to_control().

    Raises ValueError for a continuous-time, unspecified-dt, MIMO or improper (non-causal) transfer function.
    """
    dt = getattr(tf, "dt", None)
    if dt is None or isinstance(dt, bool) or not dt > 0:
        raise ValueError(f"from_control: needs a discrete transfer function with a sample time dt > 0, got dt = {dt!r}")
    num, den = tf.num, tf.den
    if len(num) != 1 or len(num[0]) != 1:
        raise ValueError("from_control: needs a SISO transfer function")
    b = _trim_leading_zeros(num[0][0])
    a = _trim_leading_zeros(den[0][0])
    nk = (len(a) - 1) - (len(b) - 1)
    if nk < 0:
        raise ValueError(f"from_control: improper transfer function (deg num {len(b) - 1} > deg den {len(a) - 1})")
    # In q^-1 the trailing zeros (the z^N padding of to_control) are zero coefficients of higher powers.
    return cls(_trim_trailing_zeros(b), _trim_trailing_zeros(a), nk, float(dt))
