#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# sketchmo-inspect --motions against the bundle's own tables read here with SQLite: every
# motion once, in id order, with its seconds (frames kept / source fps), its key posture count
# and its description; plus values known from the shipped corpus.
#   inspect_motions.py INSPECT BUNDLE
import sqlite3
import subprocess
import sys

inspect, bundle = sys.argv[1], sys.argv[2]
out = subprocess.run([inspect, "--motions", bundle], capture_output=True, text=True)
if out.returncode != 0:
    sys.exit(f"sketchmo-inspect --motions exited {out.returncode}: {out.stderr}")
lines = out.stdout.splitlines()
header = next(i for i, l in enumerate(lines) if l.split()[:3] == ["id", "seconds", "key_postures"])
rows = {}
order = []
for line in lines[header + 1:]:
    f = line.split(None, 4)
    rows[f[0]] = (float(f[1]), int(f[2]), f[3], f[4])
    order.append(f[0])

db = sqlite3.connect(f"file:{bundle}?mode=ro", uri=True)
want = db.execute(
    "SELECT name, source_frames * 1.0 / source_fps, "
    "(SELECT count(*) FROM keyposes k WHERE k.motion = m.id), source_format, description "
    "FROM motions m ORDER BY id").fetchall()
bad = []
if order != [w[0] for w in want]:
    bad.append(f"ids {order} != {[w[0] for w in want]}")
for name, seconds, keys, fmt, desc in want:
    got = rows.get(name)
    if got is None:
        continue
    if abs(got[0] - seconds) > 0.005 + 1e-9 or got[1] != keys or got[2] != fmt or got[3] != (desc or "-"):
        bad.append(f"{name}: printed {got}, bundle has {(round(seconds, 3), keys, fmt, desc)}")
if sum(r[1] for r in rows.values()) != db.execute("SELECT count(*) FROM keyposes").fetchone()[0]:
    bad.append("key postures do not add up to the bundle's")
# Known from assets/cmu/index.csv: 49_02 is a jump, 02_01 a walk at 120 fps (bvh and amc).
if not rows.get("49_02", (0, 0, "", ""))[3].startswith("jump"):
    bad.append(f"49_02's description: {rows.get('49_02')}")
if rows.get("02_01", (0, 0, "", ""))[3] != "walk":
    bad.append(f"02_01's description: {rows.get('02_01')}")
if any(r[1] < 1 or r[0] <= 0 for r in rows.values()):
    bad.append("a motion with no key posture or no duration")
if bad:
    print(out.stdout)
    sys.exit("\n".join(bad))
print(f"inspect --motions: {len(rows)} motions as in the bundle")
