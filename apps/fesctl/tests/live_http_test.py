#!/usr/bin/env python3
"""The live view's HTTP endpoints and its stop path (`--live`, apps/fesctl/live_server.hpp).

Usage: live_http_test.py FESCTL   (run from the source root; ctest does.)

Runs `fesctl session isotonic-cadence examples/isotonic_cadence.toml --realtime --live
127.0.0.1:0` (port 0: any free port; fesctl prints the address) and checks:

  * GET / is the self-contained page (uPlot inlined: no external script or style);
  * GET /api/state has the documented fields; simulated time advances with --realtime and
    no faster than the wall clock;
  * GET /api/stream sends "samples" events in sequence;
  * nothing but POST /api/stop accepts a POST (no endpoint changes a parameter);
  * POST /api/stop ends the session like Ctrl-C: exit code 130, the summary's Test PRBS
    stopped by operator_stop, stimulation zero from the first stopped row, which is at most
    one tick (50 ms) after the newest tick published when the stop flag was set (the
    stop's answer, t_s_at_request);
  * a non-loopback address is refused without --live-allow-remote; with it, requests
    without the printed token get 403.
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

TICK_S = 0.05
OPERATOR_STOP_CODE = 1  # runtime::StopReason::operator_stop


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def start(fesctl, out, extra):
    cmd = [fesctl, "session", "isotonic-cadence", "examples/isotonic_cadence.toml", "--out", out,
           "--no-plots", "--realtime"] + extra
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    line = proc.stderr.readline()
    m = re.search(r"live view at (http://\S+)", line)
    if not m:
        proc.kill()
        fail(f"no live view address printed, got {line!r}")
    return proc, m.group(1)


def request(url, method="GET", timeout=5):
    req = urllib.request.Request(url, method=method, data=b"" if method != "GET" else None)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.headers.get("Content-Type", ""), r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type", ""), e.read()


def state(base):
    status, ctype, body = request(base + "api/state")
    if status != 200 or "application/json" not in ctype:
        fail(f"/api/state: {status} {ctype}")
    return json.loads(body)


def wait_for_samples(base, proc):
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            fail(f"fesctl exited early with {proc.returncode}: {proc.stderr.read()}")
        s = state(base)
        if s["seq"] > 0:
            return s
        time.sleep(0.1)
    fail("no sample within 30 s")


def read_stream(base, seconds):
    events = []
    with urllib.request.urlopen(base + "api/stream", timeout=5) as r:
        if "text/event-stream" not in r.headers.get("Content-Type", ""):
            fail("/api/stream is not text/event-stream")
        end = time.monotonic() + seconds
        event = None
        while time.monotonic() < end:
            line = r.readline().decode().rstrip("\n")
            if line.startswith("event: "):
                event = line[len("event: "):]
            elif line.startswith("data: ") and event == "samples":
                events.append(json.loads(line[len("data: "):]))
    return events


def main():
    fesctl = os.path.abspath(sys.argv[1])
    tmp = tempfile.mkdtemp(prefix="fesctl_live_http_")

    # --- refused addresses and bad values: nothing runs
    for bad, needle in (("0.0.0.0:0", "not a loopback address"), ("nonsense", "expected HOST:PORT"),
                        ("127.0.0.1:70000", "not in 0..65535")):
        r = subprocess.run([fesctl, "session", "isotonic-cadence", "examples/isotonic_cadence.toml", "--out",
                            os.path.join(tmp, "refused"), "--live", bad], capture_output=True, text=True, timeout=30)
        if r.returncode != 1 or needle not in r.stderr:
            fail(f"--live {bad}: exit {r.returncode}, stderr {r.stderr!r} (expected 1 and '{needle}')")
    print("refused: 0.0.0.0 without --live-allow-remote, 'nonsense', port 70000")

    # --- the endpoints during a --realtime session
    out = os.path.join(tmp, "run")
    proc, base = start(fesctl, out, ["--live", "127.0.0.1:0"])
    try:
        status, ctype, page = request(base)
        page = page.decode()
        if status != 200 or "text/html" not in ctype or "uPlot" not in page or 'id="stop"' not in page:
            fail(f"GET /: {status} {ctype}, uPlot/stop button missing")
        if re.search(r"<script[^>]*\bsrc=|<link[^>]*stylesheet", page):
            fail("the page loads a script or style from elsewhere (it must be self-contained)")
        s0 = wait_for_samples(base, proc)
        w0 = time.monotonic()
        for key in ("t_s", "trial", "stage", "cadence_rpm", "reference_rpm", "pulse_width_us", "stimulation_on",
                    "stop_reason"):
            if key not in s0:
                fail(f"/api/state has no '{key}': {s0}")
        if s0["trial"] != "prbs" or s0["stop_reason"] is not None or len(s0["pulse_width_us"]) < 1:
            fail(f"/api/state while Test PRBS runs: {s0}")
        events = read_stream(base, 1.5)
        seqs = [x["seq"] for batch in events for x in batch]
        if len(seqs) < 10 or seqs != sorted(seqs) or len(set(seqs)) != len(seqs):
            fail(f"/api/stream: {len(seqs)} samples in 1.5 s, in order: {seqs == sorted(seqs)}")
        # nothing but the stop accepts a POST, and nothing is changed by trying
        for path in ("", "api/state", "api/stream", "api/start", "api/parameters", "api/stimulation"):
            status, _, _ = request(base + path, "POST")
            if status < 400:
                fail(f"POST /{path} answered {status}: only /api/stop may take a POST")
        for method in ("PUT", "DELETE", "PATCH"):
            status, _, _ = request(base + "api/stop", method)
            if status < 400:
                fail(f"{method} /api/stop answered {status}")
        status, _, _ = request(base + "api/stop")  # GET must not stop
        if status < 400:
            fail(f"GET /api/stop answered {status}")
        s1 = state(base)
        w1 = time.monotonic()
        if s1["stop_reason"] is not None:
            fail("the session stopped before POST /api/stop")
        dt_sim, dt_wall = s1["t_s"] - s0["t_s"], w1 - w0
        if not (0.5 < dt_sim <= dt_wall + 2 * TICK_S):
            fail(f"--realtime: simulated time advanced {dt_sim:.2f} s in {dt_wall:.2f} s of wall time")
        print(f"--realtime: {dt_sim:.2f} s of simulated time in {dt_wall:.2f} s of wall time")

        status, _, body = request(base + "api/stop", "POST")
        if status != 200:
            fail(f"POST /api/stop: {status} {body}")
        t_answered = json.loads(body)["t_s_at_request"]  # the newest tick when the flag was set
        try:
            rc = proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            fail("the session did not end within 30 s of POST /api/stop")
    finally:
        if proc.poll() is None:
            proc.kill()
    if rc != 130:
        fail(f"exit code {rc} after POST /api/stop, expected 130 (operator stop): {proc.stderr.read()}")
    summary = json.load(open(os.path.join(out, "summary.json")))
    if summary["stop_reasons"]["prbs"] != "operator_stop":
        fail(f"summary stop reason {summary['stop_reasons']}")
    with open(os.path.join(out, "logs", "prbs.csv")) as f:
        rows = list(csv.DictReader(f))
    stopped = [r for r in rows if float(r["stopped"]) != 0]
    if not stopped or int(float(stopped[0]["stopped"])) != OPERATOR_STOP_CODE:
        fail("the journal has no operator-stop row")
    t_stop = float(stopped[0]["t_s"])
    pw = [k for k in rows[0] if re.fullmatch(r"pw_ch\d+_us", k)]
    if any(float(r[k]) != 0 for r in stopped for k in pw):
        fail("a pulse after the operator stop")
    if t_stop > t_answered + TICK_S + 1e-9:
        fail(f"stopped at {t_stop:.3f} s, more than one tick after {t_answered:.3f} s")
    print(f"POST /api/stop: exit 130, first stopped row at t = {t_stop:.2f} s "
          f"(newest tick when the flag was set: {t_answered:.2f} s), no pulse after it")

    # --- remote: the printed token is required on every request
    proc, base = start(fesctl, os.path.join(tmp, "remote"), ["--live", "127.0.0.1:0", "--live-allow-remote"])
    try:
        m = re.search(r"\?token=([0-9a-f]{32})$", base)
        if not m:
            fail(f"no token in {base}")
        bare = base.split("?")[0]
        for path in ("", "api/state"):
            status, _, _ = request(bare + path)
            if status != 403:
                fail(f"GET /{path} without the token: {status}, expected 403")
        status, _, _ = request(bare + "api/stop?token=" + "0" * 32, "POST")
        if status != 403:
            fail(f"POST /api/stop with a wrong token: {status}")
        status, _, _ = request(bare + "api/state?token=" + m.group(1))
        if status != 200:
            fail(f"GET /api/state with the token: {status}")
        status, _, _ = request(bare + "api/stop?token=" + m.group(1), "POST")
        if status != 200 or proc.wait(timeout=30) != 130:
            fail("the token's POST /api/stop did not stop the session with exit 130")
    finally:
        if proc.poll() is None:
            proc.kill()
    print("--live-allow-remote: 403 without or with a wrong token, 200 and the stop with it")
    print("PASS")


if __name__ == "__main__":
    main()
