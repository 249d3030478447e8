"""A design spec given as a dict, written as the TOML text of a design file (docs/design.md).

The dict has the keys of a design file: top-level ``description``, tables ``plant``,
``controller`` and optionally ``repetitive``. Writing TOML and letting the C++ reader parse
it keeps one reader for both forms: unknown keys and wrong types are refused with the same
message that names the key, and defaults are filled in the same way.
"""

import math
import numbers

__all__ = ["dumps"]


def _value(value, key):
    """One TOML value: string, boolean, number, array or inline table."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        x = float(value)
        if not math.isfinite(x):
            raise ValueError(f"{key} = {value!r}: must be a finite number")
        return repr(x)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
        return f'"{escaped}"'
    if isinstance(value, dict):
        items = ", ".join(f"{k} = {_value(v, f'{key}.{k}')}" for k, v in value.items())
        return "{ " + items + " }" if items else "{}"
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return _value(value.tolist(), key)
    if isinstance(value, (list, tuple)):
        numbers_only = all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in value)
        if numbers_only and not all(isinstance(v, numbers.Integral) for v in value):
            value = [float(v) for v in value]  # coefficients [1, -0.985]: one type, as a design file writes them
        return "[" + ", ".join(_value(v, f"{key}[{i}]") for i, v in enumerate(value)) + "]"
    raise ValueError(f"{key} = {value!r}: cannot be written to a design file (type {type(value).__name__})")


def dumps(spec):
    """TOML text of the design spec ``spec`` (a dict with the keys of a design file)."""
    if not isinstance(spec, dict):
        raise ValueError(f"design spec must be a dict or a path, got {type(spec).__name__}")
    top = [f"{k} = {_value(v, k)}" for k, v in spec.items() if not isinstance(v, dict)]
    tables = []
    for name, table in spec.items():
        if isinstance(table, dict):
            tables.append(f"[{name}]")
            tables.extend(f"{k} = {_value(v, f'{name}.{k}')}" for k, v in table.items())
    return "\n".join(top + tables) + "\n"
