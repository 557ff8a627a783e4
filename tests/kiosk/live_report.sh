#!/bin/sh
# SPDX-License-Identifier: MIT
# The live kiosk (SDL dummy driver, no tablet) writes its report when SIGTERM stops it, as
# systemd does: the same format as a headless replay (REPORT.md), of a session with no pen.
#   live_report.sh KIOSK BUNDLE OUT_DIR
set -u
kiosk=$1 bundle=$2 out=$3
mkdir -p "$out"
# The log too: the background child truncates it only once it runs, and the wait below could
# otherwise find an earlier run's "first frame" line and stop the kiosk too soon.
rm -f "$out/live_report.json" "$out/live_report.log"
SDL_VIDEODRIVER=dummy "$kiosk" --bundle "$bundle" --windowed --width 640 --height 360 \
  --device /nonexistent/event99 --report "$out/live_report.json" > "$out/live_report.log" 2>&1 &
pid=$!
n=0
until grep -q "first frame after" "$out/live_report.log"; do
  n=$((n + 1))
  [ $n -gt 300 ] && { echo "no first frame in 30 s"; cat "$out/live_report.log"; kill $pid; exit 1; }
  sleep 0.1
done
kill -TERM $pid
wait $pid
rc=$?
cat "$out/live_report.log"
[ $rc = 0 ] || { echo "exit status $rc after SIGTERM, not 0"; exit 1; }
python3 - "$out/live_report.json" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
want = {"format": "sketchmo-kiosk-report", "version": 1, "session": "", "device": "",
        "events": 0, "strokes": 0, "drops": 0, "device_lost": False, "sketches": [],
        "final_screen": "attract"}
bad = {k: (r.get(k), v) for k, v in want.items() if r.get(k) != v}
frame = r.get("frame", {})
if (frame.get("width"), frame.get("height")) != (640, 360) or len(frame.get("pixel_hash", "")) != 16:
    bad["frame"] = (frame, "640x360 with a pixel hash")
if not r.get("duration_s", 0) > 0:
    bad["duration_s"] = (r.get("duration_s"), "> 0")
if bad:
    print("live report differs (got, want):", bad)
    sys.exit(1)
print("live report on SIGTERM: as expected")
EOF
