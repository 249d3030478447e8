"""Shared fixtures: the fesctl command line (FESCTL_CLI, set by CTest) whose JSON the package must match."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root():
    """The source tree (examples/, docs/)."""
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """run(args...) -> the JSON document the command line prints for `fesctl args... --json`."""
    program = os.environ.get("FESCTL_CLI", str(ROOT / "build" / "apps" / "fesctl" / "fesctl"))
    if not os.path.exists(program):
        pytest.fail(f"the fesctl command line is not built: {program} (FESCTL_CLI)")

    def run(*args):
        done = subprocess.run([program, *map(str, args)], cwd=ROOT, capture_output=True, text=True)
        assert done.returncode == 0, f"fesctl {' '.join(map(str, args))}: {done.stderr}"
        return json.loads(done.stdout)

    return run


def without_header(document):
    """The document without the keys every command adds (fesctl_version, command)."""
    return {k: v for k, v in document.items() if k not in ("fesctl_version", "command")}
