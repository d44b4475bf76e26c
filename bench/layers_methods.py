#!/usr/bin/python3
"""Both ways of making the layers side by side (issue 16): `isolayer run` on every model with
slice.layers = surface and = volume, one run at a time, and each run's own figures from its
report.json.

    /usr/bin/python3 bench/layers_methods.py [--build DIR] [--models DIR] [--keep DIR] [--set KEY=VALUE]... [MODEL ...]

MODEL is a file name in --models (default ../shared/models) or a path (verify.py's list by
default). Prints one markdown row per model and method: layers, HT above 1.5 curved against
planar (Eq. 1 at layer boundary points, the slice stage's figure), Eq. 11 rebuilds, layers dipping
into printed material, thickness min / max, and the verifier's deposited volume, coverage,
unsupported bead area (curved / planar), colliding head poses and verdict, with the slice
stage's time and the whole run's. A run failing its verification (exit 3) is a row like the
others; a part refused (exit 2) is a row with the reason; any other failure stops the script.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import ROOT  # noqa: E402
from verify import MODELS, plan_one  # noqa: E402

METHODS = ["surface", "volume"]


def row(name, method, r, wall):
    ht, layers, v = r["ht"], r["layers"], r["verify"]
    c = v["collisions"]
    t = layers["thickness_mm"]
    return (f"| {name} | {method} | {layers['count']} | {100 * ht['curved']['fraction_above']:.2f} / "
            f"{100 * ht['planar']['fraction_above']:.2f} % | {layers['rectifications']} | {layers['intersections']} "
            f"| {t['min']:.2f} / {t['max']:.2f} | {100 * v['volume_ratio']:.1f} % | {100 * v['coverage']:.1f} % "
            f"| {v['unsupported_area_mm2']:.0f} / {v['planar_unsupported_area_mm2']:.0f} "
            f"| {c['material'] + c['plate']} of {c.get('head_moves', c['head_poses'])} | {v['verdict']} "
            f"| {r['timing_s'].get('slice', 0):.1f} | {wall:.1f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("--keep", help="keep each run in KEEP/<model>-<method>")
    ap.add_argument("--set", action="append", default=[], help="a parameter for every run")
    ap.add_argument("model", nargs="*", default=MODELS)
    a = ap.parse_args()
    print("| model | layers | count | HT > 1.5 curved / planar | Eq. 11 rebuilds | intersections | thickness mm "
          "| volume | coverage | unsupported mm², curved / planar | collisions | verdict | slice s | run s |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|")
    for m in a.model:
        path = m if os.path.sep in m else os.path.join(a.models, m)
        name = os.path.splitext(os.path.basename(m))[0]
        for method in METHODS:
            with tempfile.TemporaryDirectory() as tmp:
                out = os.path.join(a.keep, f"{name}-{method}") if a.keep else tmp
                r, why, wall = plan_one(a.build, path, out, a.set + [f"slice.layers={method}"], "layers_methods.py")
                print(f"| {name} | {method} | refused: {why} |" if why else row(name, method, r, wall), flush=True)

if __name__ == "__main__":
    main()
