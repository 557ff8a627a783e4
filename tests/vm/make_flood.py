#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes the SYN_DROPPED scenario's events (evemu E: lines) for the Intuos4 6x9 of
tests/data/pen into OUT_DIR:

  flood_before.evemu  the pen comes near, touches and draws a little (the kiosk sees this);
  flood.evemu         the same stroke goes on for FLOOD_FRAMES frames, far more than the
                      kernel's per-client buffer holds, then the pen lifts and leaves. The
                      kiosk is stopped meanwhile, so the kernel drops the overflow.
"""
import os
import sys

EV_SYN, EV_KEY, EV_ABS, EV_MSC = 0, 1, 3, 4
ABS_X, ABS_Y, ABS_PRESSURE, ABS_DISTANCE = 0x00, 0x01, 0x18, 0x19
BTN_TOOL_PEN, BTN_TOUCH = 0x140, 0x14A
MSC_SERIAL = 0
FLOOD_FRAMES = 3000  # x 5 events: the evdev buffer of this device holds a few hundred


class Writer:
    def __init__(self, path, t0):
        self.f = open(path, "w")
        self.t = t0

    def ev(self, typ, code, value):
        sec, usec = divmod(self.t, 1_000_000)
        self.f.write(f"E: {sec}.{usec:06d} {typ:04x} {code:04x} {value}\n")

    def frame(self, events, step_us):
        for e in events:
            self.ev(*e)
        self.ev(EV_MSC, MSC_SERIAL, 1234)
        self.ev(EV_SYN, 0, 0)
        self.t += step_us


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    x, y = 12000, 9000
    w = Writer(os.path.join(out, "flood_before.evemu"), 1_000_000)
    w.frame([(EV_ABS, ABS_X, x), (EV_ABS, ABS_Y, y), (EV_ABS, ABS_DISTANCE, 20),
             (EV_KEY, BTN_TOOL_PEN, 1)], 5000)
    w.frame([(EV_ABS, ABS_DISTANCE, 0), (EV_ABS, ABS_PRESSURE, 600), (EV_KEY, BTN_TOUCH, 1)],
            5000)
    for i in range(40):
        x += 60
        y += 40
        w.frame([(EV_ABS, ABS_X, x), (EV_ABS, ABS_Y, y), (EV_ABS, ABS_PRESSURE, 600 + i)], 5000)
    w.f.close()
    # The flood: 1 us apart, so evemu-play sends it as fast as it can.
    w = Writer(os.path.join(out, "flood.evemu"), 2_000_000)
    for i in range(FLOOD_FRAMES):
        x += 1 if (i // 500) % 2 == 0 else -1
        y += 1 if (i // 700) % 2 == 0 else -1
        w.frame([(EV_ABS, ABS_X, x), (EV_ABS, ABS_Y, y), (EV_ABS, ABS_PRESSURE, 500 + i % 100)], 1)
    w.frame([(EV_ABS, ABS_PRESSURE, 0), (EV_KEY, BTN_TOUCH, 0)], 1)
    w.frame([(EV_ABS, ABS_DISTANCE, 30), (EV_KEY, BTN_TOOL_PEN, 0)], 1)
    w.f.close()


if __name__ == "__main__":
    main()
