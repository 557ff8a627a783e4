# DERIVED FILE: mechanically converted from an evemu recording, NOT an original `libinput record` output.
# origin: ../wacom-cintiq_13hd_touch_pen_taps-evemu_devices.evemu (see ../README.md for upstream repo, commit and path)
# timestamps are re-based so that the first event is at 0.000000 (as libinput record does)
version: 1
ndevices: 1
libinput:
  version: "n/a (converted from evemu)"
  git: "unknown"
system:
  kernel: "4.7.0-rc5+"
  dmi: "dmi:bvnLENOVO:bvrJBET53WW(1.18):bd09/14/2015:svnLENOVO:pn20BWS43R0P:pvrThinkPadT450s:rvnLENOVO:rn20BWS43R0P:rvrNotDefined:cvnLENOVO:ct10:cvrNone:"
devices:
- node: /dev/input/event0
  evdev:
    # Name: Wacom Cintiq 13HD touch Pen
    name: "Wacom Cintiq 13HD touch Pen"
    id: [3, 1386, 819, 272]
    codes:
      0: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15] # EV_SYN
      1: [320, 321, 322, 323, 324, 330, 331, 332] # EV_KEY
      3: [0, 1, 2, 8, 24, 25, 26, 27, 40] # EV_ABS
    absinfo:
      0: [400, 59152, 4, 0, 200]
      1: [400, 33448, 4, 0, 200]
      2: [-900, 899, 0, 0, 287]
      8: [0, 1023, 0, 0, 0]
      24: [0, 2047, 0, 0, 0]
      25: [0, 63, 1, 0, 0]
      26: [-64, 63, 1, 0, 57]
      27: [-64, 63, 1, 0, 57]
      40: [0, 0, 0, 0, 0]
    properties: [1]
  events:
  - evdev:
    - [  0,      0,   3,   0,   27246]
    - [  0,      0,   3,   1,   10992]
    - [  0,      0,   3,  25,      31]
    - [  0,      0,   3,  26,      19]
    - [  0,      0,   3,  27,      32]
    - [  0,      0,   3,  40, 1050626]
    - [  0,      0,   1, 320,       1]
    - [  0,      0,   4,   0, 897625000]
    - [  0,      0,   0,   0,       0]
  - evdev:
    - [  0,   1931,   3,   0,   27082]
    - [  0,   1931,   3,   1,   11006]
    - [  0,   1931,   4,   0, 897625000]
    - [  0,   1931,   0,   0,       0]
  - evdev:
    - [  0,   5001,   3,   0,   26787]
    - [  0,   5001,   3,   1,   11090]
    - [  0,   5001,   3,  27,      31]
    - [  0,   5001,   4,   0, 897625000]
    - [  0,   5001,   0,   0,       0]
  - evdev:
    - [  0,  11015,   3,   0,   26614]
    - [  0,  11015,   3,   1,   11162]
    - [  0,  11015,   3,  26,      18]
    - [  0,  11015,   3,  27,      30]
    - [  0,  11015,   4,   0, 897625000]
    - [  0,  11015,   0,   0,       0]
  - evdev:
    - [  0,  16970,   3,   0,   26449]
    - [  0,  16970,   3,   1,   11239]
    - [  0,  16970,   3,  26,      17]
    - [  0,  16970,   3,  27,      28]
    - [  0,  16970,   4,   0, 897625000]
    - [  0,  16970,   0,   0,       0]
  - evdev:
    - [  0,  26973,   3,   0,   26256]
    - [  0,  26973,   3,   1,   11326]
    - [  0,  26973,   3,  26,      16]
    - [  0,  26973,   3,  27,      26]
    - [  0,  26973,   4,   0, 897625000]
    - [  0,  26973,   0,   0,       0]
  - evdev:
    - [  0,  27961,   3,   0,   26092]
    - [  0,  27961,   3,   1,   11411]
    - [  0,  27961,   3,  24,     223]
    - [  0,  27961,   1, 330,       1]
    - [  0,  27961,   4,   0, 897625000]
    - [  0,  27961,   0,   0,       0]
  - evdev:
    - [  0,  32930,   3,   0,   25933]
    - [  0,  32930,   3,   1,   11521]
    - [  0,  32930,   3,  25,      30]
    - [  0,  32930,   4,   0, 897625000]
    - [  0,  32930,   0,   0,       0]
