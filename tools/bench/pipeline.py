#!/usr/bin/env python3
"""Times the pipeline end to end on the test models and prints a markdown table.

    python3 tools/bench/pipeline.py [--models DIR] [MODEL ...]

Runs `build/bin/isolayer run MODEL -o TMP --force` (build first with tools/setup) under
GNU time for the peak memory, and reads the per-stage times and the layer figures from the
run's report.json. Default models: the paper's four kinds (bunny, kitten, y_branch, cow,
ring, arch_ring). Targets (issue: curved layers): contours + fill + harmonic on bunny.obj
under 2 s on a 2-core machine.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_MODELS = ["bunny.obj", "kitten.obj", "y_branch.obj", "cow.obj", "ring.obj", "arch_ring.obj"]


def run(model_path, out):
    cmd = ["/usr/bin/time", "-f", "%M", os.path.join(ROOT, "build", "bin", "isolayer"), "run", model_path,
           "-o", out, "--force", "-q"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{model_path}: isolayer run failed:\n{p.stderr}")
    peak_kib = int(p.stderr.strip().splitlines()[-1])
    with open(os.path.join(out, "report.json")) as f:
        return json.load(f), peak_kib / 1024.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("model", nargs="*", default=DEFAULT_MODELS)
    args = ap.parse_args()
    stages = ["field", "contours", "fill", "harmonic"]
    print("| model | faces | levels | patches | " + " | ".join(f"{s} s" for s in stages) +
          " | curved layers s | total s | peak MiB | non-simple | clipped |")
    print("|---|---:|---:|---:|" + "---:|" * len(stages) + "---:|---:|---:|---:|---:|")
    for m in args.model:
        with tempfile.TemporaryDirectory() as out:
            r, peak = run(os.path.join(args.models, m), out)
        t = r["timing_s"]
        layers = sum(t.get(s, 0.0) for s in ("contours", "fill", "harmonic"))
        print(f"| {m} | {r['model']['faces']} | {r['contours']['levels']} | {r['contours']['patches']} | " +
              " | ".join(f"{t.get(s, 0.0):.2f}" for s in stages) +
              f" | {layers:.2f} | {t['total']:.2f} | {peak:.0f} | {r['fill']['non_simple_projections']} |"
              f" {r['harmonic']['clipped_layers']} |")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
