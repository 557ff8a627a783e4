#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Judges one VM scenario (tests/vm/scenarios.sh) on the host: the live kiosk's reports from
the VM against the direct headless replay of the same recordings (REPORT.md), plus what each
scenario proves on its own. Prints every mismatch; exit 1 on any."""
import argparse
import json
import os
import re
import subprocess
import sys

WIDTH, HEIGHT = 960, 540  # as KIOSK in scenarios.sh
# What the pen and the flow made of the events: must be equal, live or replayed. Left out:
# session, events (the kernel drops repeated values), duration_s, timeouts, frame, playback
# time (wall-clock dependent).
SAME_KEYS = ["strokes", "undos", "drops", "sketches", "sequence", "motions", "final_screen",
             "message", "ignored_taps"]

failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL: " + msg)


def expect(cond, msg):
    if not cond:
        fail(msg)
    return cond


class Ctx:
    def __init__(self, a):
        self.a = a
        self.cache = {}

    def out(self, name):
        return os.path.join(self.a.out, name)

    def live(self, name):
        path = self.out(name + ".json")
        if not expect(os.path.exists(path), f"{name}: the live kiosk wrote no report\n"
                      + self.tail(name)):
            return None
        with open(path) as f:
            r = json.load(f)
        expect(r.get("format") == "sketchmo-kiosk-report" and r.get("version") == 1,
               f"{name}: not a version 1 kiosk report")
        return r

    def tail(self, name):
        p = self.out(name + ".log")
        return open(p).read()[-3000:] if os.path.exists(p) else "(no log)"

    def log(self, name):
        p = self.out(name + ".log")
        return open(p).read() if os.path.exists(p) else ""

    def exit_ok(self, name):
        p = self.out(name + ".exit")
        code = open(p).read().strip() if os.path.exists(p) else "missing"
        expect(code == "0", f"{name}: the kiosk exited with {code} on SIGTERM, not 0\n"
               + self.tail(name))

    def headless(self, rel):
        """The direct replay of tests/data/REL, as the kiosk's own --headless run reports it."""
        if rel in self.cache:
            return self.cache[rel]
        rep = os.path.join(self.a.work, "headless-" + os.path.basename(rel) + ".json")
        cmd = [self.a.kiosk, "--bundle", self.a.bundle, "--headless", "-q", "--width",
               str(WIDTH), "--height", str(HEIGHT), "--replay",
               os.path.join(self.a.data, rel), "--report", rep]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"headless replay of {rel} failed: {p.stderr}")
            return None
        with open(rep) as f:
            self.cache[rel] = json.load(f)
        return self.cache[rel]

    def same(self, name, live, ref, keys=SAME_KEYS):
        if live is None or ref is None:
            return
        for k in keys:
            if live.get(k) != ref.get(k):
                fail(f"{name}: '{k}' differs: live {json.dumps(live.get(k))[:600]}"
                     f" / direct replay {json.dumps(ref.get(k))[:600]}")


def pen_devices(log):
    """The devices the kiosk opened, in order: (node, name)."""
    return re.findall(r"pen device (/dev/input/event\d+): (.*)", log)


def thumb_distance(a, b):
    xs = [int(a[i:i + 2], 16) for i in range(0, len(a), 2)]
    ys = [int(b[i:i + 2], 16) for i in range(0, len(b), 2)]
    if len(xs) != len(ys) or not xs:
        return 1e9
    return sum(abs(x - y) for x, y in zip(xs, ys)) / len(xs)


def check_recordings(c, files):
    expect(files, "recordings: no recording named")
    for f in files:
        stem = os.path.basename(f)[:-len(".evemu")]
        name = "rec-" + stem
        live, ref = c.live(name), c.headless(f)
        c.exit_ok(name)
        if live is None or ref is None:
            continue
        c.same(name, live, ref, SAME_KEYS + ["device"])
        expect(not live["device_lost"], f"{name}: the device still there, yet reported lost")
        # The drawing screen shows the strokes (the attract screen is an animation: skipped).
        if live["final_screen"] == "drawing":
            d = thumb_distance(live["frame"]["thumbnail"], ref["frame"]["thumbnail"])
            expect(d <= 1.0, f"{name}: the strokes on screen differ from the direct replay's "
                   f"(thumbnail mean difference {d:.2f} > 1)")
        print(f"{stem}: {live['strokes']} strokes, {len(live['sketches'])} sketches, "
              f"final screen {live['final_screen']}, {live['events']} events live / "
              f"{ref['events']} recorded: as the direct replay")


def check_unplug(c, _):
    live, ref = c.live("unplug"), c.headless("sessions/device_vanishes.evemu")
    c.exit_ok("unplug")
    expect("waiting for it to come back" in c.log("unplug"), "unplug: the kiosk never saw the loss")
    if live is None or ref is None:
        return
    expect(live["device_lost"] is True, "unplug: the report does not say the device was lost")
    expect(ref["strokes"] == 3, f"unplug: the reference has {ref['strokes']} strokes, not 3")
    c.same("unplug", live, ref, ["strokes", "undos", "drops", "sketches", "final_screen",
                                 "device", "device_lost"])
    d = thumb_distance(live["frame"]["thumbnail"], ref["frame"]["thumbnail"])
    expect(d <= 3.0, f"unplug: the live screen is not the direct replay's (thumbnail mean "
           f"difference {d:.2f} > 3): strokes or the disconnected notice differ")
    print(f"unplug: device lost, {live['strokes']} strokes kept, screen {live['final_screen']},"
          f" thumbnail within {d:.2f} of the direct replay")


def check_syn_dropped(c, _):
    live, ref = c.live("syn_dropped"), c.headless("pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu")
    c.exit_ok("syn_dropped")
    if live is None or ref is None:
        return
    expect(live["drops"] == 1, f"syn_dropped: {live['drops']} drops counted, not 1")
    # One stroke before the flood, then the recording's own, each begun afresh: a pen left
    # "down" by a missed resync would glue the recording's first stroke onto the old one.
    expect(live["strokes"] == 1 + ref["strokes"],
           f"syn_dropped: {live['strokes']} strokes, not 1 + {ref['strokes']}")
    expect(live["undos"] == ref["undos"], "syn_dropped: undos differ")
    expect(not live["device_lost"], "syn_dropped: reported the device lost")
    expect("waiting for it to come back" not in c.log("syn_dropped"),
           "syn_dropped: the kiosk took the overflow for an unplug")
    print(f"syn_dropped: 1 drop, {live['strokes']} strokes (1 before the flood + "
          f"{ref['strokes']} of the recording)")


def check_replug(c, _):
    live = c.live("replug")
    c.exit_ok("replug")
    refs = [c.headless("sessions/device_vanishes.evemu"),
            c.headless("sessions/drawing_in_progress.evemu"),
            c.headless("pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu")]
    log = c.log("replug")
    opened = [n for _, n in pen_devices(log)]
    expect(opened == ["Wacom Intuos5 M Pen", "Wacom Intuos5 M Pen", "Wacom Intuos4 6x9"],
           f"replug: opened {opened}, not the tablet, itself again, then the Intuos4")
    expect(log.count("waiting for it to come back") == 2, "replug: not 2 losses seen")
    if live is None or None in refs:
        return
    want = sum(r["strokes"] for r in refs)
    expect(live["strokes"] == want, f"replug: {live['strokes']} strokes, not {want} "
           f"({' + '.join(str(r['strokes']) for r in refs)})")
    expect(live["device"] == "Wacom Intuos4 6x9", f"replug: device {live['device']}")
    expect(not live["device_lost"], "replug: still lost at the end")
    print(f"replug: {opened}, {live['strokes']} strokes in all")


def check_two_devices(c, _):
    pen = c.headless("pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu")
    touch = c.headless("pen/touch-fallback/atmel-maxtouch_1_finger_drag-evemu_devices.evemu")
    nodes = {}
    for k in ("touch", "pen"):
        p = c.out(f"two_devices.{k}_node.txt")
        nodes[k] = open(p).read().strip() if os.path.exists(p) else "?"
    for name, want_node, ref in (("two_default", nodes["pen"], pen),
                                 ("two_touch", nodes["touch"], touch),
                                 ("two_pen", nodes["pen"], pen)):
        live = c.live(name)
        c.exit_ok(name)
        opened = pen_devices(c.log(name))
        expect([n for n, _ in opened] == [want_node],
               f"{name}: opened {opened}, not {want_node}")
        if live is None or ref is None:
            continue
        c.same(name, live, ref, ["device", "strokes", "undos", "sketches", "final_screen"])
        print(f"{name}: read {live['device']} ({want_node}), {live['strokes']} strokes")


def check_grab(c, _):
    live, ref = c.live("grab"), c.headless("pen/wacom-intuos4_6x9_stylus_tap-evemu_devices.evemu")
    c.exit_ok("grab")
    expect("cannot grab" not in c.log("grab"), "grab: the kiosk could not grab")

    def count(k):
        p = c.out(f"grab.{k}.txt")
        return int(open(p).read().strip() or -1) if os.path.exists(p) else -1
    # Bytes read by `cat` on the node: 24 per input_event on x86-64.
    during, after = count("during") // 24, count("after") // 24
    expect(during == 0, f"grab: another reader saw {during} events while the kiosk held the pen")
    expect(after > 100, f"grab: after the kiosk exited the other reader saw {after} events")
    p = c.out("grab.record_during.txt")
    said = open(p).read() if os.path.exists(p) else ""
    expect("grabbed" in said, f"grab: evemu-record did not find the device grabbed: {said[:300]}")
    if live is not None and ref is not None:
        c.same("grab", live, ref, ["strokes", "undos", "sketches", "final_screen"])
    print(f"grab: other reader saw {during} events during, {after} after the kiosk")


def check_unprivileged(c, _):
    live, ref = c.live("unpriv"), c.headless("pen/wacom-intuos4_6x9_stylus_drag-evemu_devices.evemu")
    c.exit_ok("unpriv")
    log = c.log("unpriv")
    ident = log.splitlines()[0] if log else ""
    expect(ident.startswith("uid=1000(kiosk) gid=1000(kiosk)") and "101(input)" in ident
           and "(root)" not in ident, f"unpriv: ran as '{ident}'")
    if live is not None and ref is not None:
        c.same("unpriv", live, ref, ["device", "strokes", "undos", "sketches", "final_screen"])
    # The control: outside the group the node cannot be opened, so the same run gets no pen.
    no = c.live("unpriv_no_group")
    c.exit_ok("unpriv_no_group")
    nolog = c.log("unpriv_no_group")
    expect(nolog.startswith("uid=1001(visitor)") and "input" not in nolog.splitlines()[0],
           "unpriv_no_group: not run as the visitor user")
    if no is not None:
        expect(no["device"] == "" and no["strokes"] == 0,
               f"unpriv_no_group: got the pen ({no['device']}, {no['strokes']} strokes)"
               " without being in the input group")
    print(f"unprivileged: {ident}: {live['strokes'] if live else '?'} strokes; "
          "outside the input group: no pen")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--out", required=True)
    p.add_argument("--kiosk", required=True)
    p.add_argument("--bundle", required=True)
    p.add_argument("--data", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("scenario")
    p.add_argument("args", nargs="*")
    a = p.parse_args()
    c = Ctx(a)
    checks = {"recordings": check_recordings, "syn_dropped": check_syn_dropped,
              "unplug": check_unplug, "replug": check_replug, "two_devices": check_two_devices,
              "grab": check_grab, "unprivileged": check_unprivileged}
    if a.scenario not in checks:
        fail(f"no check for scenario {a.scenario}")
    else:
        checks[a.scenario](c, a.args)
    if failures:
        print(f"{a.scenario}: {len(failures)} failed checks")
        return 1
    print(f"{a.scenario}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
