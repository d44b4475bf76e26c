#!/usr/bin/python3
"""Times the slice stage alone (field.h5 made first, not timed) and prints a markdown table.

    /usr/bin/python3 bench/slice.py [--models DIR] [--set KEY=VALUE ...] [MODEL ...]

For each model: `isolayer-field` once, then `isolayer-slice` under GNU time (wall time and
peak memory), and the figures of the slice.h5 report (layers, Eq. 11 rebuilds,
intersections, HT curved against planar). Also times the curved decomposition alone
(slice.planar_baseline=false) so the planar baseline's share shows. Default models:
bunny.obj (target: under 3 s on this 2-core machine) and bunny_large.stl.
"""
import argparse
import json
import os
import subprocess
import tempfile

import h5py  # Debian's python3-h5py (tools/setup installs it)

from run import ROOT, timed as timed_run  # bench/run.py: GNU time around a command

BIN = os.path.join(ROOT, "build", "bin")


def timed(cmd):
    wall, peak, _, _ = timed_run(cmd, " ".join(cmd))
    return wall, peak


def report(path):
    with h5py.File(path, "r") as f:
        return json.loads(f.attrs["report"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("--set", action="append", default=[], help="extra stage parameter overrides")
    ap.add_argument("model", nargs="*", default=["bunny.obj", "bunny_large.stl"])
    a = ap.parse_args()
    sets = [x for s in a.set for x in ("--set", s)]
    print("| model | layers | patches | Eq. 11 rebuilds | intersections | HT>1.5 curved | HT>1.5 planar "
          "| slice s | curved only s | peak MiB |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for m in a.model:
        with tempfile.TemporaryDirectory() as d:
            field, sl = os.path.join(d, "field.h5"), os.path.join(d, "slice.h5")
            subprocess.run([os.path.join(BIN, "isolayer-field"), os.path.join(a.models, m), "-o", field, "-q"],
                           check=True)
            wall, peak = timed([os.path.join(BIN, "isolayer-slice"), field, "-o", sl, "-q"] + sets)
            r = report(sl)
            curved_s, _ = timed([os.path.join(BIN, "isolayer-slice"), field, "-o", sl + ".c.h5", "-q",
                                 "--set", "slice.planar_baseline=false"] + sets)
        L, ht = r["layers"], r["ht"]
        print(f"| {m} | {L['count']} | {L['patches']} | {L['rectifications']} | {L['intersections']} "
              f"| {100 * ht['curved']['fraction_above']:.2f} % | {100 * ht['planar']['fraction_above']:.2f} % "
              f"| {wall:.1f} | {curved_s:.1f} | {peak:.0f} |", flush=True)


if __name__ == "__main__":
    main()
