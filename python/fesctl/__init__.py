"""fesctl: model-based control of functional electrical stimulation, as a Python library.

The flow of the command line, on numpy arrays (docs/architecture.md): ``prbs`` designs a test
signal, ``identify`` estimates a model from a recorded test (thesis §5.7, Table 2.1),
``design`` computes a 2-DOF RST controller with its analysis (thesis chapter 2: LQG
(2.44)-(2.47), pole placement, repetitive control (2.66); margins (2.16)-(2.20)), ``Rst``
runs it sample by sample (2.76)-(2.77), ``ilc`` holds the variable-pass-length learning
control of Seel/Schauer/Raisch 2013, ``simulate_cycling`` runs the virtual FES cyclist and
``run_session`` a whole experiment procedure. Results carry the keys of the command line's
JSON. Errors are ValueError (bad input; the message names the value) or RuntimeError.
"""

import os

from . import _interop
from ._fesctl import (  # noqa: F401
    Design,
    Identification,
    Model,
    Rst,
    __version__,
    identify,
    prbs,
    run_session,
    session_names,
    simulate_cycling,
)
from ._fesctl import _design_file, _design_toml
from ._spec_toml import dumps as _spec_dumps
from . import ilc  # noqa: E402,F401

Model.to_control = _interop.to_control
Model.from_control = classmethod(_interop.from_control)


def design(spec):
    """Design a 2-DOF RST controller and analyse it (thesis §2.3.8; LQG (2.44)-(2.47), margins (2.16)-(2.20)).

    ``spec`` is the path of a design file (TOML, docs/design.md, examples/design/) or a dict with
    the same keys: ``{"plant": {"num": [...], "den": [...], "nk": 3, "Ts_s": 0.05, ...},
    "controller": {"method": "lqg", "rho": 0.1, ...}, "repetitive": {...}}``. Returns a Design
    with the numbers of ``fesctl design --json``. Raises ValueError naming a bad key or value,
    or the design condition that failed.
    """
    if isinstance(spec, (str, os.PathLike)):
        return _design_file(os.fspath(spec))
    return _design_toml(_spec_dumps(spec), "design spec (dict)")


__all__ = [
    "Design",
    "Identification",
    "Model",
    "Rst",
    "design",
    "identify",
    "ilc",
    "prbs",
    "run_session",
    "session_names",
    "simulate_cycling",
]
