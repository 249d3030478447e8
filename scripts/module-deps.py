#!/usr/bin/env python3
"""Prints each module's declared fesctl dependencies (DEPS of fesctl_module in
src/<module>/CMakeLists.txt), one line per module: "<module>: dep dep ...".

With --check docs/architecture.md it compares them with the "may use" column of the
module table there and exits 1 naming every difference, so the documented layering is the
one the build enforces (a CTest case runs this)."""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def declared_deps():
    order = re.search(r"set\(FESCTL_MODULES([^)]*)\)", (ROOT / "CMakeLists.txt").read_text())
    modules = order.group(1).split()
    deps = {}
    for m in modules:
        cmake = ROOT / "src" / m / "CMakeLists.txt"
        if not cmake.exists():
            continue
        text = re.sub(r"#.*", "", cmake.read_text())
        call = re.search(r"fesctl_module\((.*?)\)", text, re.S)
        if not call:
            continue
        words = call.group(1).split()
        listed, in_deps = [], False
        for w in words:
            if w in ("DEPS", "TEST_DEPS", "TEST_LABELS", "NAME", "RECURSE"):
                in_deps = w == "DEPS"
                continue
            if in_deps and w.startswith("fesctl::"):
                listed.append(w[len("fesctl::"):])
        deps[m] = listed
    return modules, deps


def documented_deps(doc):
    table = {}
    for line in doc.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and re.fullmatch(r"`[a-z_]+`", cells[0]):
            used = re.findall(r"`([a-z_]+)`", cells[2])
            table[cells[0].strip("`")] = used
    return table


def main():
    modules, deps = declared_deps()
    if len(sys.argv) == 3 and sys.argv[1] == "--check":
        doc = documented_deps(pathlib.Path(sys.argv[2]))
        problems = []
        for m, listed in deps.items():
            if m not in doc:
                problems.append(f"{m}: in the build, not in the table")
            elif sorted(doc[m]) != sorted(listed):
                problems.append(f"{m}: build DEPS {sorted(listed)} but the table says {sorted(doc[m])}")
        for m in doc:
            if m not in deps:
                problems.append(f"{m}: in the table, not in the build")
        for p in problems:
            print(p)
        print(f"{len(deps)} modules checked, {len(problems)} differences")
        return 1 if problems else 0
    for m in modules:
        if m in deps:
            print(f"{m}: {' '.join(deps[m])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
