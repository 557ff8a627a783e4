# SPDX-License-Identifier: MIT
# The scenarios run inside the test VM (sourced by tests/vm/init, busybox sh). Each writes
# what the host checks into /out: the kiosk's report (NAME.json), its stderr (NAME.log) and
# its exit status (NAME.exit), plus notes (NAME.*.txt). tests/vm/check.py decides pass/fail
# on the host; nothing here judges, so a broken VM shows up as missing files, not as a pass.

KIOSK="sketchmo-kiosk --bundle /data/bundle.sketchmo --windowed --width 960 --height 540"

# wait_for FILE PATTERN [COUNT] [SECONDS]: until PATTERN is in FILE COUNT times (default 1).
wait_for() {
  n=0
  # grep -c prints nothing for a file not there yet (a background job may not have opened
  # it): count that as 0, never as "bad number", which would end the wait at once.
  while c=$(grep -c "$2" "$1" 2>/dev/null); [ "${c:-0}" -lt "${3:-1}" ]; do
    n=$((n + 1))
    [ $n -gt $((${4:-60} * 10)) ] && { echo "timeout waiting for '$2' in $1"; return 1; }
    sleep 0.1
  done
}

# dev_up TAG FILE: a uinput device with FILE's description; sets DEV_NODE and TAG's pid file.
dev_up() {
  # The old file goes first: the background shell truncates it only when it gets to run, and
  # wait_for could meanwhile find the previous device's node in it (a replugged tag then
  # played into "": the flaky vm_replug and recording failures).
  rm -f "/tmp/$1.dev"
  evemu-device "$2" > "/tmp/$1.dev" 2>&1 &
  echo $! > "/tmp/$1.pid"
  wait_for "/tmp/$1.dev" "/dev/input/event" 1 30 || return 1
  DEV_NODE=$(sed -n 's|.*\(/dev/input/event[0-9]*\).*|\1|p' "/tmp/$1.dev" | head -n 1)
  echo "device $1: $(cat "/tmp/$1.dev")"
}
# dev_down TAG: destroys the device (evemu-device exits, the kernel removes the node).
dev_down() {
  kill "$(cat "/tmp/$1.pid")"
  wait "$(cat "/tmp/$1.pid")" 2>/dev/null
  echo "device $1 removed"
}
# play NODE FILE: the events of FILE in their recorded timing.
play() {
  evemu-play "$1" < "$2"
  echo "played $2 into $1 (exit $?)"
}

# kiosk_up NAME [FLAGS...]: the live kiosk on SDL's dummy driver, report to /out/NAME.json;
# returns once its first frame is out. As $AS_USER when set.
kiosk_up() {
  name=$1
  shift
  if [ -n "$AS_USER" ]; then
    su "$AS_USER" -s /bin/sh -c "id; SDL_VIDEODRIVER=dummy exec $KIOSK --report /out/$name.json $*" \
      > "/out/$name.log" 2>&1 &
  else
    SDL_VIDEODRIVER=dummy $KIOSK --report "/out/$name.json" "$@" > "/out/$name.log" 2>&1 &
  fi
  KIOSK_PID=$!
  wait_for "/out/$name.log" "first frame after" 1 120
}
# kiosk_down NAME: SIGTERM, as systemd stops it; records the exit status.
kiosk_down() {
  kill -TERM "$KIOSK_PID"
  wait "$KIOSK_PID"
  echo $? > "/out/$1.exit"
}

# Every recording named: its own device, a fresh kiosk finding it by capability, the events
# in real time, then SIGTERM.
scenario_recordings() {
  for f in "$@"; do
    stem=$(basename "$f" .evemu)
    dev_up rec "/data/$f" || continue
    kiosk_up "rec-$stem"
    wait_for "/out/rec-$stem.log" "pen device" 1 10
    # As in the other scenarios: let the kiosk's loop settle after opening the device (one
    # run under load drew 0 strokes of 1 when played at once; not understood, not seen since).
    sleep 0.5
    play "$DEV_NODE" "/data/$f"
    sleep 0.5
    kiosk_down "rec-$stem"
    dev_down rec
  done
}

# The kiosk reads a pen that is down, is stopped (SIGSTOP), the kernel's buffer overflows
# with the rest of that stroke, the pen lifts and leaves; resumed (SIGCONT), it must resync
# to "no pen", then draw the next recording as strokes of their own.
scenario_syn_dropped() {
  dev_up pen /data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu || return 1
  kiosk_up syn_dropped
  wait_for /out/syn_dropped.log "pen device" 1 10
  play "$DEV_NODE" /data/vm/flood_before.evemu
  sleep 0.5
  kill -STOP "$KIOSK_PID"
  play "$DEV_NODE" /data/vm/flood.evemu
  kill -CONT "$KIOSK_PID"
  sleep 1
  play "$DEV_NODE" /data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu
  sleep 0.5
  kiosk_down syn_dropped
  dev_down pen
}

# The tablet is unplugged with the pen down in its third stroke.
scenario_unplug() {
  dev_up pen /data/sessions/device_vanishes.evemu || return 1
  kiosk_up unplug
  wait_for /out/unplug.log "pen device" 1 10
  play "$DEV_NODE" /data/sessions/device_vanishes.evemu
  dev_down pen
  wait_for /out/unplug.log "waiting for it to come back" 1 10
  sleep 0.5
  kiosk_down unplug
}

# Unplug mid-stroke, the same tablet back, then a different model: all without a restart.
scenario_replug() {
  dev_up pen /data/sessions/device_vanishes.evemu || return 1
  kiosk_up replug
  wait_for /out/replug.log "pen device" 1 10
  play "$DEV_NODE" /data/sessions/device_vanishes.evemu
  dev_down pen
  wait_for /out/replug.log "waiting for it to come back" 1 10
  dev_up pen /data/sessions/device_vanishes.evemu || return 1
  wait_for /out/replug.log "pen device" 2 15
  play "$DEV_NODE" /data/sessions/drawing_in_progress.evemu
  dev_down pen
  wait_for /out/replug.log "waiting for it to come back" 2 10
  dev_up other /data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu || return 1
  wait_for /out/replug.log "pen device" 3 15
  play "$DEV_NODE" /data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu
  sleep 0.5
  kiosk_down replug
  dev_down other
}

# A touch screen and a pen tablet at once: by capability the pen wins (even with the touch
# screen created first and busy); --device takes the touch screen when told.
scenario_two_devices() {
  touch_file=/data/pen/touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu
  pen_file=/data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu
  dev_up touch "$touch_file" || return 1
  touch_node=$DEV_NODE
  dev_up pen "$pen_file" || return 1
  pen_node=$DEV_NODE
  echo "$touch_node" > /out/two_devices.touch_node.txt
  echo "$pen_node" > /out/two_devices.pen_node.txt
  kiosk_up two_default
  wait_for /out/two_default.log "pen device" 1 10
  play "$touch_node" "$touch_file" &
  bg=$!
  play "$pen_node" "$pen_file"
  wait $bg
  sleep 0.5
  kiosk_down two_default
  kiosk_up two_touch --device "$touch_node"
  wait_for /out/two_touch.log "pen device" 1 10
  play "$pen_node" "$pen_file" &
  bg=$!
  play "$touch_node" "$touch_file"
  wait $bg
  sleep 0.5
  kiosk_down two_touch
  kiosk_up two_pen --device "$pen_node"
  wait_for /out/two_pen.log "pen device" 1 10
  play "$pen_node" "$pen_file"
  sleep 0.5
  kiosk_down two_pen
  dev_down pen
  dev_down touch
}

# The kiosk grabs the pen: a plain reader of the node (cat, which does not care about
# grabs) gets none of its events while the kiosk runs, and gets them once it has exited;
# evemu-record, which checks, says the device is grabbed.
scenario_grab() {
  f=/data/pen/wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu
  dev_up pen "$f" || return 1
  kiosk_up grab
  wait_for /out/grab.log "pen device" 1 10
  cat "$DEV_NODE" > /tmp/spy_during.bin &
  spy=$!
  evemu-record "$DEV_NODE" > /out/grab.record_during.txt 2>&1 &
  rec=$!
  sleep 1
  play "$DEV_NODE" "$f"
  sleep 0.5
  kill "$spy" "$rec" 2>/dev/null
  kiosk_down grab
  cat "$DEV_NODE" > /tmp/spy_after.bin &
  spy=$!
  sleep 1
  play "$DEV_NODE" "$f"
  sleep 0.5
  kill "$spy"
  wc -c < /tmp/spy_during.bin > /out/grab.during.txt
  wc -c < /tmp/spy_after.bin > /out/grab.after.txt
  dev_down pen
}

# The kiosk as a user in the `input` group (the group udev gives event nodes), not root; and,
# as the control, a user outside it, who must not get the pen.
scenario_unprivileged() {
  f=/data/pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu
  dev_up pen "$f" || return 1
  chgrp input "$DEV_NODE"
  chmod 0660 "$DEV_NODE"
  ls -l "$DEV_NODE"
  chmod 0777 /out
  AS_USER=kiosk kiosk_up unpriv
  wait_for /out/unpriv.log "pen device" 1 10
  play "$DEV_NODE" "$f"
  sleep 0.5
  kiosk_down unpriv
  AS_USER=visitor kiosk_up unpriv_no_group
  sleep 1
  play "$DEV_NODE" "$f"
  sleep 0.5
  kiosk_down unpriv_no_group
  dev_down pen
}
