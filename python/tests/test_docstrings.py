"""Every public name of the package has a docstring of its own (not only pybind11's signature line)."""

import inspect
import re

import fesctl

SIGNATURE = re.compile(r"^\s*[\w.]+\(.*\)( -> .*)?\s*$")


def own_text(obj):
    """The docstring without the signature lines pybind11 puts first."""
    doc = inspect.getdoc(obj) or ""
    lines = [line for line in doc.splitlines() if not SIGNATURE.match(line)]
    return "\n".join(lines).strip()


def public_names():
    for module in (fesctl, fesctl.ilc):
        yield module.__name__, module
        for name in module.__all__:
            obj = getattr(module, name)
            yield f"{module.__name__}.{name}", obj
            if inspect.isclass(obj):
                for member, value in vars(obj).items():
                    if member.startswith("_") and member != "__init__":
                        continue
                    yield f"{module.__name__}.{name}.{member}", getattr(obj, member)


def test_every_public_name_has_a_docstring():
    names = list(public_names())
    assert len(names) > 60
    missing = [name for name, obj in names if not own_text(obj)]
    assert missing == [], f"no docstring: {missing}"


def test_the_docstrings_cite_the_seeds_equations():
    for obj in (fesctl.design, fesctl.identify, fesctl.Model.margins, fesctl.Design.at, fesctl.Rst, fesctl.ilc.analyze):
        assert re.search(r"\(\d\.\d+\)|\(\d\)|§", own_text(obj)), obj
