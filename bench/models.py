#!/usr/bin/python3
"""The README's per-model slice and path tables: `isolayer run` on every model, one at a time.

    /usr/bin/python3 bench/models.py [--build DIR] [--models DIR] [MODEL ...]

Prints two markdown tables from each run's report.json: the slice figures (layers, Eq. 11
rebuilds, intersections, thickness, HT curved against planar, slice time) and the path
figures (length, points, passes, strokes, links, thickness in bounds, axis turns before and
after smoothing, path time). Runs go through bench/run.py's `timed`, so a failure stops it.
"""
import argparse
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import ROOT, timed  # noqa: E402

MODELS = ["bunny.obj", "kitten.obj", "y_branch.obj", "cow.obj", "ring.obj", "arch_ring.obj", "mushroom.obj",
          "tilted_cylinder.obj", "overhang_t.obj", "bunny_large.stl"]


def slice_row(name, r):
    L, h, T = r["layers"], r["ht"], r["layers"]["thickness_mm"]
    inter = str(L["intersections"])
    if L.get("trimmed_patches"):
        inter += f" ({L['trimmed_patches']} layer trimmed, {L['trimmed_faces']} faces)"
    return (f"| {name} | {r['model']['faces']} | {L['count']} | {L['patches']} | {L['rectifications']} | {inter} "
            f"| {T['min']:.2f} / {T['median']:.2f} / {T['max']:.1f} | {100 * h['curved']['fraction_above']:.2f} % "
            f"| {100 * h['planar']['fraction_above']:.2f} % | {h['curved']['max']:.2f} / {h['planar']['max']:.2f} "
            f"| {h['curved']['p99']:.2f} / {h['planar']['p99']:.2f} | {r['timing_s']['slice']:.1f} |")


def path_row(name, r):
    P, n = r["path"], r["layers"]["count"]
    turn = P["max_axis_turn_deg"]
    return (f"| {name} | {P['length_mm'] / 1000:.1f} | {P['points']} | {P['passes']} ({P['sub_layer_passes']}) "
            f"| {P['strokes']} | {P['links']} | {P['strokes'] / n:.1f} | {100 * P['fraction_thickness_in_bounds']:.3f} % "
            f"| {turn['raw']:.1f}° → {turn['smoothed']:.1f}° | {r['timing_s']['path']:.2f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("model", nargs="*", default=MODELS)
    a = ap.parse_args()
    reports = []
    for m in a.model:
        with tempfile.TemporaryDirectory() as out:
            timed([os.path.join(a.build, "bin", "isolayer"), "run", os.path.join(a.models, m), "-o", out, "-q"],
                  f"isolayer run {m}", ok=(0, 3))
            with open(os.path.join(out, "report.json")) as f:
                reports.append((os.path.splitext(m)[0], json.load(f)))
    print("| model | faces | layers | patches | Eq. 11 rebuilds | intersections | thickness min / median / max mm "
          "| HT > 1.5 curved | HT > 1.5 planar | HT max curved / planar | HT p99 curved / planar | slice s |")
    print("|---|---:|---:|---:|---:|---:|---|---:|---:|---|---|---:|")
    for name, r in reports:
        print(slice_row(name, r))
    print()
    print("| model | path m | points | passes (sub-layer) | strokes = travels | ring links | strokes per layer "
          "| pass thickness in [τ_l, τ_u] | largest turn of consecutive axes, raw → smoothed | path s |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---|---:|")
    for name, r in reports:
        print(path_row(name, r))


if __name__ == "__main__":
    main()
