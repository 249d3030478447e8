#!/usr/bin/env python3
"""A simulated session's results do not depend on how its threads are scheduled.

Usage: serialised_threads_test.py FESCTL VALGRIND   (run from the source root; ctest does.)

Runs `fesctl session isotonic-cadence examples/isotonic_cadence.toml --json --no-plots`
twice: as it is, and under `valgrind --tool=none`, which runs one thread at a time and lets
the session's loop thread run for long stretches while the recorder's writer thread waits
(the starvation a loaded 2-core machine causes now and then). Both summaries must be the
same document (without "timing", the wall clock per tick, and with the output folder
named "<out>"), and no trial may have dropped a journal row.

Before the recorder filled its in-memory columns on the loop thread and waited for the
writer in simulated time, the serialised run dropped 705 of the 4800 PRBS rows, the
identification saw a gapped record and every number after it moved (B = 0.0037237 instead
of 0.0037027).
"""
import json
import subprocess
import sys
import tempfile

CONFIG = "examples/isotonic_cadence.toml"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(command, out):
    done = subprocess.run(command + ["session", "isotonic-cadence", CONFIG, "--out", out, "--json", "--no-plots"],
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        fail(f"{' '.join(command)} exited with {done.returncode}: {done.stderr[-2000:]}")
    return json.loads(done.stdout)


def comparable(document, out):
    kept = {k: v for k, v in document.items() if k != "timing"}
    return json.loads(json.dumps(kept).replace(out, "<out>"))


def dropped_rows(document):
    """Every "log_rows_dropped" in the document, with the path to it."""
    found = []

    def walk(node, path):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == "log_rows_dropped":
                    found.append((path + "/" + k, v))
                walk(v, path + "/" + k)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{path}/{i}")

    walk(document, "")
    return found


def main():
    if len(sys.argv) != 3:
        fail(__doc__)
    fesctl, valgrind = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        plain_out, serial_out = tmp + "/plain", tmp + "/serial"
        plain = run([fesctl], plain_out)
        serial = run([valgrind, "--tool=none", "-q", fesctl], serial_out)
    counts = dropped_rows(serial)
    if not counts:
        fail("the summary reports no log_rows_dropped at all")
    lost = [(p, n) for p, n in counts if n != 0]
    if lost:
        fail(f"journal rows dropped with serialised threads: {lost}")
    a, b = comparable(plain, plain_out), comparable(serial, serial_out)
    if a != b:
        differing = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        fail(f"the serialised run's summary differs in {differing}")
    print(f"serialised threads: same summary, 0 journal rows dropped in {len(counts)} trials")


if __name__ == "__main__":
    main()
