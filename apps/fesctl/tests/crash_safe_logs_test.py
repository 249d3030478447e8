#!/usr/bin/env python3
"""kill -9 of a session running in real time through the emulator: what is on disk.

Usage: crash_safe_logs_test.py FESCTL [SECONDS]   (run from the source root; ctest does.)

Runs `fesctl session isotonic-cadence` on examples/isotonic_cadence.toml with its
commented channels (Table 6.1, what hardware needs) and `--devices
emulated-rehastim2,rider=S1` (the real ScienceMode2 driver on the emulator's pty, wall-clock
time), waits until the first trial's journal (logs/prbs.csv) exists, lets it run SECONDS
(default 3.5 s), sends SIGKILL and checks every journal on disk:

  * CSV: the header, then complete rows of as many numbers as the header has names; only
    the very last line may be partial (a row cut by the kill). The journal's time column
    reaches to within 1 s of the trial time at the kill (the recorder flushes every second
    of row time; the trial time is taken from the moment the journal appeared, which
    makes the measured loss an upper bound).
  * MAT: a MAT file is written when a trial closes, so a killed trial has none; any MAT on
    disk must load (scipy.io.loadmat under /usr/bin/python3; skipped with a message when
    scipy is missing).

Prints "journal loss after kill -9: X s" (the figure in docs/runtime.md).
"""
import csv
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

SCIPY = "/usr/bin/python3"


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check_csv(path):
    """Returns (rows, last_t) of a journal; fails on anything but one partial last line."""
    with open(path, newline="") as f:
        text = f.read()
    lines = text.split("\n")
    if not lines or not lines[0]:
        fail(f"{path}: no header")
    header = next(csv.reader([lines[0]]))
    if header[0] != "t_s":
        fail(f"{path}: first column is {header[0]!r}, not t_s")
    body = lines[1:]
    partial = None
    if body and body[-1] == "":
        body = body[:-1]  # the file ends with a newline: no partial row
    elif body:
        partial = body[-1]  # no newline at the end: the last line was cut by the kill
        body = body[:-1]
    last_t = -math.inf
    for i, line in enumerate(body, start=2):
        cells = line.split(",")
        if len(cells) != len(header):
            fail(f"{path}:{i}: {len(cells)} cells, header has {len(header)}: {line[:80]!r}")
        try:
            values = [float(c) for c in cells]
        except ValueError:
            fail(f"{path}:{i}: not a number in {line[:80]!r}")
        if values[0] <= last_t:
            fail(f"{path}:{i}: time {values[0]} does not increase")
        last_t = values[0]
    if partial is not None and len(partial.split(",")) > len(header):
        fail(f"{path}: the partial last line has too many cells: {partial[:80]!r}")
    return len(body), last_t, partial is not None


def check_mat(path):
    probe = subprocess.run([SCIPY, "-c", "import scipy.io"], capture_output=True)
    if probe.returncode != 0:
        print(f"skipped: {path} not loaded (scipy missing under {SCIPY})")
        return
    r = subprocess.run([SCIPY, "-c", "import sys, scipy.io; m = scipy.io.loadmat(sys.argv[1]); "
                        "print(len([k for k in m if not k.startswith('__')]))", path],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{path} does not load: {r.stderr.strip()[-300:]}")
    print(f"ok: {path} loads ({r.stdout.strip()} variables)")


def main():
    fesctl = sys.argv[1]
    run_s = float(sys.argv[2]) if len(sys.argv) > 2 else 3.5
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "run")
        session_file = os.path.join(work, "isotonic_emulated.toml")
        channel_keys = ("# [[stimulation.channel]]", "# muscle", "# start_deg", "# stop_deg", "# current_mA")
        with open("examples/isotonic_cadence.toml") as f, open(session_file, "w") as g:
            for line in f:
                g.write(line[2:] if line.startswith(channel_keys) else line)
        cmd = [fesctl, "session", "isotonic-cadence", session_file, "--out", out,
               "--devices", "emulated-rehastim2,rider=S1", "--no-plots", "--quiet"]
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        journal = os.path.join(out, "logs", "prbs.csv")
        deadline = time.monotonic() + 60.0
        while not os.path.exists(journal):
            if proc.poll() is not None:
                fail(f"the session ended (exit {proc.returncode}) before its journal appeared: "
                     f"{proc.stderr.read().decode()[-500:]}")
            if time.monotonic() > deadline:
                proc.kill()
                fail("no journal after 60 s")
            time.sleep(0.005)
        appeared = time.monotonic()
        time.sleep(run_s)
        trial_time_s = time.monotonic() - appeared
        if proc.poll() is not None:
            fail(f"the session ended (exit {proc.returncode}) before the kill")
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        if proc.returncode != -signal.SIGKILL:
            fail(f"exit {proc.returncode}, not killed")
        logs = os.path.join(out, "logs")
        worst_loss_s = 0.0
        for name in sorted(os.listdir(logs)):
            path = os.path.join(logs, name)
            if name.endswith(".csv"):
                rows, last_t, cut = check_csv(path)
                print(f"ok: {path}: {rows} complete rows up to t = {last_t:.2f} s"
                      f"{', then one partial row' if cut else ''}")
                if name == "prbs.csv":
                    loss_s = trial_time_s - last_t
                    worst_loss_s = max(worst_loss_s, loss_s)
                    if rows == 0 or loss_s > 1.0:
                        fail(f"{path}: the journal ends at {last_t} s, the trial had run {trial_time_s:.2f} s "
                             f"when it was killed: {loss_s:.2f} s lost (at most 1 s allowed)")
            elif name.endswith(".mat"):
                check_mat(path)
        print(f"journal loss after kill -9: {worst_loss_s:.2f} s (trial time at the kill {trial_time_s:.2f} s)")


if __name__ == "__main__":
    main()
