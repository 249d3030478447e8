#!/usr/bin/env bash
# scripts/tick-lateness.sh [DURATION_S] [HOGS] [OUT_DIR] [LIVE]: tick lateness of the runtime loop
# in real time through the RehaStim2 driver and the byte-exact RehaStim2 + MOTOmed emulator
# (--devices emulated-rehastim2): the isotonic cadence session of examples/tick_lateness.toml
# with a Test PRBS of DURATION_S seconds (default 600), while HOGS busy loops (default 0)
# compete for the CPUs. Prints the machine, the load, and the PRBS trial's timing from
# summary.json: tick lateness p50 / p99 / max, missed ticks, whether the loop ran at
# SCHED_FIFO, log rows dropped, and whether the trial completed or the safety supervisor
# stopped it. Needs build/apps/fesctl/fesctl (or FESCTL=path).
# LIVE (default none): browser -- the session serves its live view (--live 127.0.0.1:0)
# and headless Chromium (/usr/bin/chromium) shows the page for the whole trial; stalled --
# the live view with a client that opens the sample stream and never reads from it.
set -euo pipefail
cd "$(dirname "$0")/.."
duration_s="${1:-600}"
hogs="${2:-0}"
live="${4:-none}"
out="${3:-runs/tick-lateness-${duration_s}s-${hogs}hogs-live-${live}}"
case "$live" in none | browser | stalled) ;; *) echo "LIVE = '$live': none, browser or stalled" >&2; exit 1 ;; esac
fesctl="${FESCTL:-build/apps/fesctl/fesctl}"
mkdir -p "$out"
sed "s/^duration_s = 600 /duration_s = ${duration_s} /" examples/tick_lateness.toml > "$out/session.toml"
hog_pids=()
stop_hogs() { for p in "${hog_pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
client_pid=""
stop_client() { [ -n "$client_pid" ] && kill "$client_pid" 2>/dev/null || true; client_pid=""; }
trap 'stop_hogs; stop_client' EXIT
for ((i = 0; i < hogs; i++)); do
  (while :; do :; done) &
  hog_pids+=("$!")
done
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
live_args=()
[ "$live" != none ] && live_args=(--live 127.0.0.1:0)
"$fesctl" session isotonic-cadence "$out/session.toml" --devices emulated-rehastim2,rider=S1 --out "$out/run" \
  "${live_args[@]}" >"$out/stdout.txt" 2>"$out/stderr.txt" &
session_pid=$!
if [ "$live" != none ]; then
  url=""
  for _ in $(seq 1 100); do
    url=$(grep -o 'http://[^ ]*' "$out/stderr.txt" 2>/dev/null | head -1 || true)
    [ -n "$url" ] && break
    sleep 0.1
  done
  [ -n "$url" ] || { echo "no live view address in $out/stderr.txt" >&2; exit 1; }
  if [ "$live" = browser ]; then
    /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --remote-debugging-port=0 \
      --user-data-dir="$out/chromium-profile" "$url" >"$out/chromium.txt" 2>&1 &
  else
    # connects, asks for the stream and never reads: the server's send buffer fills
    /usr/bin/python3 -c 'import socket,sys,time,urllib.parse as u; p=u.urlsplit(sys.argv[1]); s=socket.create_connection((p.hostname,p.port)); s.setsockopt(socket.SOL_SOCKET,socket.SO_RCVBUF,4096); s.sendall(b"GET /api/stream HTTP/1.1\r\nHost: x\r\n\r\n"); time.sleep(1e6)' "$url" &
  fi
  client_pid=$!
fi
wait "$session_pid" || true
stop_client
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
stop_hogs
/usr/bin/python3 - "$out/run/summary.json" "$duration_s" "$hogs" "$load_before" "$load_after" "$live" <<'PY'
import json, os, subprocess, sys
summary, duration, hogs, before, after, live = sys.argv[1:]
doc = json.load(open(summary))
t, prbs = doc["timing"]["prbs"], doc["prbs"]
model = next((l.split(":", 1)[1].strip() for l in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines()
              if l.startswith("Model name")), "?")
print(f"machine: {os.cpu_count()} CPUs ({model}); load average before {before}, after {after}")
print(f"Test PRBS {duration} s through emulated-rehastim2, {hogs} CPU hogs, live view: {live}: {t['ticks']} ticks, "
      f"loop {'SCHED_FIFO' if t['loop_realtime'] else 'normal scheduling'}; "
      + ("completed" if prbs["completed"] else f"STOPPED at {prbs['stop_time_s']:.2f} s: {prbs['stop_reason']}"))
print(f"tick lateness p50 {t['tick_lateness_p50_us']:.0f} us, p99 {t['tick_lateness_p99_us']:.0f} us, "
      f"max {t['tick_lateness_max_us']:.0f} us; missed ticks {t['missed_ticks']}; overruns {t['overruns']}; "
      f"log rows dropped {t['log_rows_dropped']}; tick work mean {t['tick_compute_mean_us']:.1f} us, "
      f"max {t['tick_compute_max_us']:.0f} us")
PY
