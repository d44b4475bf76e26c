#!/usr/bin/python3
"""What the verifier's colliding moves hit, from runs kept by `bench/verify.py --keep DIR`
(DIR/<model>/verify.h5, print.gcode, report.json; needs python3-h5py):

    /usr/bin/python3 bench/collision_kinds.py DIR MODEL...

Per model: the colliding moves by what they hit (the plate, their own ;LAYER: block, a sibling
block of the same level, a level one or two below, three or more below), and how many print
moves start or end within 0.05 mm of a point the path stage reported unresolved (only the first
100 are named in report.json: the figure is a lower bound where more are unresolved).
"""
import collections
import json
import os
import sys

import h5py
import numpy as np


def kinds(d):
    f = h5py.File(os.path.join(d, "verify.h5"), "r")
    hit, block = f["collisions/hit_block"][:], f["collisions/block"][:]
    line, printing = f["collisions/line"][:], f["collisions/print"][:]
    layers, ends, want = [], {}, set(line.tolist())
    cur = np.zeros(3)
    with open(os.path.join(d, "print.gcode")) as g:
        for n, l in enumerate(g, 1):
            if l.startswith(";LAYER:"):
                layers.append(int(l.split()[0][7:]))
            elif l.startswith(("G0 ", "G1 ")):
                new = cur.copy()
                for w in l.split()[1:]:
                    if w[0] in "XYZ":
                        new["XYZ".index(w[0])] = float(w[1:])
                if n in want:
                    ends[n] = (cur.copy(), new.copy())
                cur = new
    c = collections.Counter()
    for b, h in zip(block, hit):
        if h < 0:
            c["plate"] += 1
        elif h == b:
            c["own block"] += 1
        elif layers[h] == layers[b]:
            c["sibling"] += 1
        else:
            c["1-2 levels below" if layers[b] - layers[h] <= 2 else "3+ levels below"] += 1
    with open(os.path.join(d, "report.json")) as r:
        named = json.load(r)["path"]["clearance"]["unresolved_points"]
    u = np.array([p["position_mm"] for p in named]) if named else np.zeros((0, 3))
    at = sum(1 for i in range(len(line)) if printing[i] and len(u) and
             min(np.linalg.norm(u - e, axis=1).min() for e in ends[line[i]]) < 0.05)
    return c, at, int(printing.sum())


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    print("| model | plate | own block | sibling | 1-2 levels below | 3+ levels below | print moves at unresolved points |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for m in sys.argv[2:]:
        c, at, prints = kinds(os.path.join(sys.argv[1], m))
        print(f"| {m} | {c['plate']} | {c['own block']} | {c['sibling']} | {c['1-2 levels below']} "
              f"| {c['3+ levels below']} | {at} of {prints} |", flush=True)


if __name__ == "__main__":
    main()
