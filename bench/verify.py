#!/usr/bin/python3
"""The README's verification table: `isolayer run` on every model and test part, one at a time,
and the verifier's figures from each run's report.json.

    /usr/bin/python3 bench/verify.py [--build DIR] [--models DIR] [--keep DIR] [--set KEY=VALUE]... [MODEL ...]
    /usr/bin/python3 bench/verify.py --reverify DIR [MODEL ...]

--reverify runs only `isolayer verify` again on the plans an earlier --keep DIR left (a changed
verifier judging the same plans); its "verify s" and "run s" columns are then the verify
command's wall time.

MODEL is a file name in --models (default ../shared/models) or a path. Prints one markdown row per
model: layers, deposited volume over the part's, coverage, bead samples outside, unsupported bead
area against planar slicing's, head collisions, verdict, the verify stage's time and the whole
run's. A run that fails its verification (exit 3) is a row like any other, a part refused with
a reason (exit 2) a row with that reason; any other failure stops the script.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run import ROOT  # noqa: E402

MODELS = ["bunny.obj", "kitten.obj", "y_branch.obj", "cow.obj", "ring.obj", "arch_ring.obj", "mushroom.obj",
          "tilted_cylinder.obj", "overhang_t.obj", "horse.obj", "ogre.obj", "nefertiti.obj", "igea.obj",
          "bunny_large.stl"]


def row(name, r, wall):
    v = r["verify"]
    c = v["collisions"]
    return (f"| {name} | {r['layers']['count']} | {100 * v['volume_ratio']:.1f} % | {100 * v['coverage']:.1f} % "
            f"| {100 * v['fraction_outside']:.2f} % | {v['unsupported_area_mm2']:.0f} / {v['planar_unsupported_area_mm2']:.0f} "
            f"| {c['material'] + c['plate']} of {c.get('head_moves', c['head_poses'])} | {v['verdict']} | {r['timing_s'].get('verify', 0):.2f} "
            f"| {wall:.1f} |")


def plan_one(build, path, out, sets, script):
    """`isolayer run PATH -o OUT` with each of SETS, timed. Returns (report, None, wall s) for a
    plan (exit 0, or 3: failing its verification), (None, the refusal's line, wall s) for a part
    refused (exit 2); any other exit stops SCRIPT."""
    cmd = [os.path.join(build, "bin", "isolayer"), "run", path, "-o", out, "-q", "--force"]
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(["/usr/bin/time", "-f", "%e"] + cmd, capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    if p.returncode == 2:
        return None, next((l for l in lines if l.startswith("isolayer-")), lines[0]), float(lines[-1])
    if p.returncode not in (0, 3):
        raise SystemExit(f"{script}: isolayer run {' '.join(cmd[2:])} failed (exit {p.returncode}):\n{p.stderr[-3000:]}")
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f), None, float(lines[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("--keep", help="keep each run in KEEP/<model>")
    ap.add_argument("--set", action="append", default=[], help="a parameter for every run")
    ap.add_argument("--reverify", help="verify again the plans kept in this folder by an earlier --keep")
    ap.add_argument("model", nargs="*", default=MODELS)
    a = ap.parse_args()
    print("| model | layers | volume | coverage | outside | unsupported mm², curved / planar | colliding head moves "
          "| verdict | verify s | run s |")
    print("|---|---:|---:|---:|---:|---:|---:|---|---:|---:|")
    seen = set()
    for m in a.model:
        path = m if os.path.sep in m else os.path.join(a.models, m)
        name = os.path.splitext(os.path.basename(m))[0]
        if name in seen:  # two parts of one name (the demo mushroom and the public one): the folder's name too
            name = os.path.basename(os.path.dirname(os.path.abspath(path))) + "_" + name
        seen.add(name)
        if a.reverify:
            out = os.path.join(a.reverify, name)
            if not os.path.exists(os.path.join(out, "print.gcode")):
                print(f"| {name} | no plan kept in {out} |", flush=True)
                continue
            cmd = [os.path.join(a.build, "bin", "isolayer"), "verify", out, "-q"] + [x for s in a.set for x in ("--set", s)]
            p = subprocess.run(["/usr/bin/time", "-f", "%e"] + cmd, capture_output=True, text=True)
            if p.returncode not in (0, 3):
                raise SystemExit(f"verify.py: isolayer verify {out} failed (exit {p.returncode}):\n{p.stderr[-3000:]}")
            wall = float(p.stderr.strip().splitlines()[-1])
            with open(os.path.join(out, "report.json")) as f:
                r = json.load(f)
            r["timing_s"]["verify"] = wall  # the report keeps the planning run's stage times
            print(row(name, r, wall), flush=True)
            continue
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(a.keep, name) if a.keep else tmp
            r, why, wall = plan_one(a.build, path, out, a.set, "verify.py")
            print(f"| {name} | refused: {why} |" if why else row(name, r, wall), flush=True)

if __name__ == "__main__":
    main()
