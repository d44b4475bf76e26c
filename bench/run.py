#!/usr/bin/python3
"""isolayer's benchmark suite: regenerates docs/RESULTS.md and its plots in docs/bench/.

    /usr/bin/python3 bench/run.py [--build DIR] [--models DIR] [--quick] [--no-build]

One command, from a build made by tools/setup (it first brings DIR's benchmark targets up to
date with `cmake --build`, a no-op when nothing changed). In order, each timed on its own:
  1. Table 1 (the paper's): `isolayer run` on the models matching the paper's four parts,
     time per stage, total, peak memory, layer count, beside the paper's figures and the ratio.
  2. Fig. 27: HT histograms of curved against planar layers (tools/plots.py's ht_histograms).
  3. PrusaSlicer (Debian's prusa-slicer, default profile, supports on) on the same files, at the
     same time: its slicing time against ours, its support material (from its ;TYPE: comments)
     against ours, both G-code files read by the same parser.
  4. Scaling: bunny.obj refined by n x n midpoint subdivision (the same surface, n^2 as many
     faces) and bunny_large.stl; then bunny.obj at several tau0 (layer counts); fitted
     log-log exponents per stage.
  5. isolayer-bench-kernels (Google Benchmark) micro-benchmarks of the hot kernels.
Load averages (`uptime`) are recorded before and after each part: the machine is shared.
--quick: two small models and no scaling runs, written to /tmp/isolayer-bench-quick/ (for
trying the script). --out DIR: write DIR/RESULTS.md and DIR/bench/ (default: docs). Raw figures
go to bench/results.json beside the plots, so later changes can be compared with them.
"""
import argparse
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

import h5py  # Debian's python3-h5py, as tools/plots.py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import plots  # noqa: E402  (Fig. 27 is its ht_histograms, not drawn again here)

STAGES = ["field", "contours", "fill", "harmonic", "slice", "path", "post"]
DECOMPOSITION = STAGES[:5]  # the paper's "curved layer decomposition" column; path + post: "printing path generation"
TARGETS = ["isolayer"] + [f"isolayer-{s}" for s in STAGES] + ["isolayer-bench-kernels"]

# The paper's Table 1 (i7 6770k, 8 GB): facets, decomposition s, path generation s.
PAPER = {
    "Bunny": (13000, 693, 208),
    "Kitten": (8260, 310, 106),
    "Multi-branch": (6496, 157, 61),
    "Genus-one": (4170, 85, 64),
}
# Our models for the paper's four parts (the pairing).
MODELS = [("bunny.obj", "Bunny"), ("kitten.obj", "Kitten"), ("y_branch.obj", "Multi-branch"),
          ("cow.obj", "Multi-branch"), ("ring.obj", "Genus-one"), ("arch_ring.obj", "Genus-one")]
QUICK_MODELS = [("y_branch.obj", "Multi-branch"), ("arch_ring.obj", "Genus-one")]
SUBDIVISIONS = [1, 2, 3, 4]        # n: each face split into n^2 similar faces
TAU0_MM = [0.35, 0.5, 0.7, 1.0]    # within [tau_min, tau_max] = [0.3, 1.0] of the default pipeline
BUNNY_TARGET_S = 5.0
FACE_EXPONENT_TARGET = 1.2


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def load_average():
    return [round(x, 2) for x in os.getloadavg()]


def timed(cmd, what, ok=(0,)):
    """Runs cmd under GNU time: (wall s, peak MiB over the process and its children, CPU s
    (user + system), stdout). CPU time shows how much of the wall time other load took away.
    A failure stops the benchmark: a table with a silently missing row would mislead. `ok`:
    the exit statuses that are not failures (3: a plan written that fails its verification)."""
    p = subprocess.run(["/usr/bin/time", "-f", "%e %M %U %S"] + cmd, capture_output=True, text=True)
    if p.returncode not in ok:
        raise SystemExit(f"bench: {what} failed (exit {p.returncode}):\n{p.stderr[-3000:]}")
    wall, kib, user, system = p.stderr.strip().splitlines()[-1].split()
    return float(wall), int(kib) / 1024.0, float(user) + float(system), p.stdout


def input_faces(path):
    """Triangles in the file as given (before the field stage's repair and remeshing)."""
    if path.endswith(".stl"):
        with open(path, "rb") as f:
            return int.from_bytes(f.read(84)[80:84], "little")
    with open(path) as f:
        return sum(1 for line in f if line.startswith("f "))


# ---------------------------------------------------------------- isolayer runs

def run_isolayer(bin_dir, mesh, out, sets=()):
    args = [os.path.join(bin_dir, "isolayer"), "run", mesh, "-o", out, "--force", "-q"]
    for s in sets:
        args += ["--set", s]
    wall, peak, cpu, _ = timed(args, f"isolayer run {os.path.basename(mesh)} {' '.join(sets)}", ok=(0, 3))
    with open(os.path.join(out, "report.json")) as f:
        report = json.load(f)
    return {"file": os.path.basename(mesh), "faces_in": input_faces(mesh), "faces": report["model"]["faces"],
            "layers": report["layers"]["count"], "timing_s": report["timing_s"], "wall_s": wall,
            "cpu_s": cpu, "peak_mib": peak, "ht": report["ht"], "gcode": os.path.join(out, report["gcode"]["file"])}


def fig27(run_dir, png):
    """tools/plots.py's Fig. 27 histogram of one run, saved as png."""
    with tempfile.TemporaryDirectory() as d, h5py.File(os.path.join(run_dir, "slice.h5"), "r") as f:
        plots.QUIET = True
        plots.ht_histograms(f, d)
        shutil.move(os.path.join(d, "ht_histograms.png"), png)


def table1(bin_dir, models_dir, models, work, img_dir):
    rows = []
    for name, part in models:
        out = os.path.join(work, os.path.splitext(name)[0])
        log(f"table 1: {name}")
        row = run_isolayer(bin_dir, os.path.join(models_dir, name), out)
        row["part"] = part
        row["support"] = gcode_extrusion(row["gcode"])
        png = os.path.join(img_dir, f"fig27_{os.path.splitext(name)[0]}.png")
        fig27(out, png)
        row["fig27"] = os.path.relpath(png, os.path.dirname(img_dir))
        rows.append(row)
    return rows


# Where the bunny's two largest stages spend their time: each re-run alone (`--only`) in the
# Table 1 run's folder, first as it is and right after with one part switched off, so that the
# pair sees the same load (CPU time, less sensitive to load than wall time, decides the share).
# Post variants first: the slice variant rewrites slice.h5, which post reads.
VARIANTS = [("post", "post.replay_check=false", "the forward-kinematics replay of the machine file"),
            ("post", "machine.kinematics=none", "the machine G-code (leaving G*-code and viewer)"),
            ("slice", "slice.planar_baseline=false", "the planar baseline (Fig. 27's comparison)")]


def stage_alone(bin_dir, mesh, run_dir, stage, sets):
    """(stage wall s from report.json, CPU s of the whole command) of `isolayer run --only STAGE`."""
    args = [os.path.join(bin_dir, "isolayer"), "run", mesh, "-o", run_dir, "--only", stage, "--force", "-q"]
    _, _, cpu, _ = timed(args + [x for v in sets for x in ("--set", v)], f"{stage} {' '.join(sets)}")
    with open(os.path.join(run_dir, "report.json")) as f:
        return json.load(f)["timing_s"][stage], cpu


def breakdown(bin_dir, models_dir, run_dir):
    rows, mesh = [], os.path.join(models_dir, "bunny.obj")
    for stage, setting, part in VARIANTS:
        log(f"breakdown: bunny.obj --only {stage}, then with {setting}")
        full_s, full_cpu = stage_alone(bin_dir, mesh, run_dir, stage, [])
        stage_s, cpu = stage_alone(bin_dir, mesh, run_dir, stage, [setting])
        rows.append({"stage": stage, "setting": setting, "part": part, "full_s": full_s, "full_cpu_s": full_cpu,
                     "stage_s": stage_s, "cpu_s": cpu})
    return rows


# ---------------------------------------------------------------- PrusaSlicer

def gcode_extrusion(path):
    """Filament length (mm) extruded in support sections (;TYPE:Support material and
    ;TYPE:Support material interface, PrusaSlicer's feature comments) and in all, from E
    words under M82/M83 and G92 resets; the filament diameter from the file's config comment.
    Filament pushed back after a retraction is not counted again (`retracted`)."""
    absolute, e, support, total, in_support, diameter, retracted = True, 0.0, 0.0, 0.0, False, 1.75, 0.0
    with open(path, errors="replace") as f:
        for line in f:
            if line.startswith(";TYPE:"):
                in_support = line[6:].strip().startswith("Support material")
            elif line.startswith("; filament_diameter ="):
                diameter = float(line.split("=")[1].split(",")[0])
            elif line.startswith(("M82", "M83")):
                absolute = line.startswith("M82")
            elif line.startswith(("G92", "G1 ", "G0 ")):
                word = next((w for w in line.split(";")[0].split() if w[0] == "E"), None)
                if word is None:
                    continue
                value = float(word[1:])
                if line.startswith("G92"):
                    e = value
                    continue
                delta = value - e if absolute else value
                e = value if absolute else e + value
                fresh = max(delta - retracted, 0.0)
                retracted = max(retracted - delta, 0.0)
                total += fresh
                support += fresh if in_support else 0.0
    area = math.pi * diameter * diameter / 4
    return {"support_mm": support, "total_mm": total, "support_mm3": support * area, "total_mm3": total * area}


def prusa_version():
    p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "prusa-slicer"], capture_output=True, text=True)
    return p.stdout.strip() or "unknown"


def prusa(models_dir, models, work):
    exe = shutil.which("prusa-slicer")
    if exe is None:
        raise SystemExit("bench: prusa-slicer is missing; install Debian's package: sudo apt-get install -y prusa-slicer")
    rows = []
    for name, _ in models:
        log(f"prusa-slicer: {name}")
        gcode = os.path.join(work, os.path.splitext(name)[0] + ".prusa.gcode")
        wall, peak, cpu, _ = timed([exe, "--export-gcode", "--support-material", "-o", gcode,
                                    os.path.join(models_dir, name)], f"prusa-slicer {name}")
        rows.append({"file": name, "wall_s": wall, "cpu_s": cpu, "peak_mib": peak, **gcode_extrusion(gcode)})
    return rows


# ---------------------------------------------------------------- scaling

def read_obj(path):
    V, F = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                V.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                F.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    return np.array(V), np.array(F)


def subdivide(V, F, n):
    """Each triangle split into n^2 similar ones on its barycentric grid: the surface, base and
    triangle shapes stay exactly the same, only the face count grows. A grid point is keyed by
    its (vertex, weight) pairs so edge points are shared by both faces of the edge."""
    index, points, faces = {}, [], []

    def point(tri, w):
        key = tuple(sorted((int(tri[k]), w[k]) for k in range(3) if w[k]))
        if key not in index:
            index[key] = len(points)
            points.append(sum(V[v] * c for v, c in key) / n)
        return index[key]

    for tri in F:
        g = {(i, j): point(tri, (n - i - j, i, j)) for i in range(n + 1) for j in range(n + 1 - i)}
        for i in range(n):
            for j in range(n - i):
                faces.append((g[i, j], g[i + 1, j], g[i, j + 1]))
                if i + j < n - 1:
                    faces.append((g[i + 1, j], g[i + 1, j + 1], g[i, j + 1]))
    return np.array(points), np.array(faces)


def write_obj(path, V, F):
    with open(path, "w") as f:
        f.writelines(f"v {x:.10g} {y:.10g} {z:.10g}\n" for x, y, z in V)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F)


def fit_exponent(x, y):
    """Slope of log y against log x (least squares): time ~ x^slope."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    keep = y > 0
    return float(np.polyfit(np.log(x[keep]), np.log(y[keep]), 1)[0]) if keep.sum() >= 2 else float("nan")


def exponents(rows, key):
    xs = [r[key] for r in rows]
    return {s: fit_exponent(xs, [r["timing_s"].get(s, 0.0) for r in rows]) for s in STAGES + ["total"]}


def fastest_growing(rows, exps):
    """The stage with the largest exponent among those that matter (at least 5 % of the largest run's total)."""
    last = rows[-1]["timing_s"]
    big = [s for s in STAGES if last.get(s, 0.0) >= 0.05 * last["total"]]
    return max(big, key=lambda s: exps[s])


def scaling(bin_dir, models_dir, work, base_row):
    V, F = read_obj(os.path.join(models_dir, "bunny.obj"))
    faces = []
    for n in SUBDIVISIONS:
        if n == 1:
            faces.append(base_row)
            continue
        mesh = os.path.join(work, f"bunny_x{n * n}.obj")
        write_obj(mesh, *subdivide(V, F, n))
        log(f"scaling: {os.path.basename(mesh)}")
        faces.append(run_isolayer(bin_dir, mesh, os.path.join(work, f"sub{n}")))
    log("scaling: bunny_large.stl")
    large = run_isolayer(bin_dir, os.path.join(models_dir, "bunny_large.stl"), os.path.join(work, "large"))
    layers = []
    for tau0 in TAU0_MM:
        if tau0 == 0.5:
            layers.append(dict(base_row, tau0=tau0))
            continue
        log(f"scaling: bunny.obj tau0 = {tau0}")
        r = run_isolayer(bin_dir, os.path.join(models_dir, "bunny.obj"), os.path.join(work, f"tau{tau0}"),
                         [f"process.tau0_mm={tau0}"])
        layers.append(dict(r, tau0=tau0))
    layers.sort(key=lambda r: r["layers"])
    fe, le = exponents(faces, "faces"), exponents(layers, "layers")
    return {"faces": faces, "large": large, "layers": layers, "face_exponents": fe, "layer_exponents": le,
            "face_exponents_with_large": exponents(faces + [large], "faces"),
            "fastest_in_faces": fastest_growing(faces, fe), "fastest_in_layers": fastest_growing(layers, le)}



# ---------------------------------------------------------------- micro-benchmarks

def kernels(bin_dir):
    log("kernels: isolayer-bench-kernels")
    _, _, _, out = timed([os.path.join(bin_dir, "isolayer-bench-kernels"), "--benchmark_format=json"],
                      "isolayer-bench-kernels")
    rows = []
    for b in json.loads(out)["benchmarks"]:
        extra = {k: b[k] for k in ("faces", "triangles", "vertices") if k in b}
        rows.append({"name": b["name"], "time": b["real_time"], "unit": b["time_unit"],
                     "per_s": b.get("items_per_second"), **extra})
    return rows


# ---------------------------------------------------------------- RESULTS.md

def f2(x):
    return f"{x:.2f}"


def decomposition_s(t):
    return sum(t.get(s, 0.0) for s in DECOMPOSITION)


def path_s(t):
    return t.get("path", 0.0) + t.get("post", 0.0)


def md_table1(rows):
    head = ("| model (paper's part) | facets in → used | layers | " + " | ".join(f"{s} s" for s in STAGES) +
            " | decomposition s | path + post s | total s | CPU s | peak MiB | paper: facets, decomposition s + path s "
            "| paper / ours, decomposition | paper / ours, path | paper / ours, total |")
    lines = [head, "|---|---|---:|" + "---:|" * (len(STAGES) + 5) + "---|---:|---:|---:|"]
    for r in rows:
        t, (pf, pd, pp) = r["timing_s"], PAPER[r["part"]]
        d, p = decomposition_s(t), path_s(t)
        lines.append(f"| {r['file']} ({r['part']}) | {r['faces_in']} → {r['faces']} | {r['layers']} | " +
                     " | ".join(f2(t.get(s, 0.0)) for s in STAGES) +
                     f" | {f2(d)} | {f2(p)} | {f2(t['total'])} | {f2(r['cpu_s'])} | {r['peak_mib']:.0f} | {pf:,}: {pd} + {pp} "
                     f"| {pd / d:.0f} | {pp / p:.0f} | {(pd + pp) / t['total']:.0f} |")
    return lines


def md_fig27(rows):
    lines = ["| model | layers | HT > 1.5 curved | HT > 1.5 planar | HT p99 curved / planar | HT max curved / planar |",
             "|---|---:|---:|---:|---|---|"]
    for r in rows:
        c, p = r["ht"]["curved"], r["ht"]["planar"]
        lines.append(f"| {r['file']} | {r['layers']} | {100 * c['fraction_above']:.2f} % | "
                     f"{100 * p['fraction_above']:.2f} % | {c['p99']:.2f} / {p['p99']:.2f} | {c['max']:.2f} / {p['max']:.2f} |")
    lines.append("")
    lines += [f"![Fig. 27, {r['file']}]({r['fig27']})" for r in rows]
    return lines


def md_prusa(ours, theirs):
    lines = ["| model | PrusaSlicer s | isolayer total s | isolayer / PrusaSlicer | CPU s: PrusaSlicer / isolayer | "
             "PrusaSlicer peak MiB | PrusaSlicer support mm³ (% of its extrusion) | isolayer support mm³ | "
             "isolayer extruded mm³ |",
             "|---|---:|---:|---:|---|---:|---|---:|---:|"]
    for o, p in zip(ours, theirs):
        share = 100 * p["support_mm3"] / p["total_mm3"] if p["total_mm3"] else 0.0
        lines.append(f"| {o['file']} | {f2(p['wall_s'])} | {f2(o['timing_s']['total'])} | "
                     f"{o['timing_s']['total'] / p['wall_s']:.1f} | {f2(p['cpu_s'])} / {f2(o['cpu_s'])} | {p['peak_mib']:.0f} | "
                     f"{p['support_mm3']:.0f} ({share:.1f} %) | {o['support']['support_mm3']:.0f} | "
                     f"{o['support']['total_mm3']:.0f} |")
    return lines


def md_runs(rows, key, label):
    lines = [f"| {label} | facets used | layers | " + " | ".join(f"{s} s" for s in STAGES) + " | total s | peak MiB |",
             "|---|---:|---:|" + "---:|" * (len(STAGES) + 2)]
    for r in rows:
        t = r["timing_s"]
        lines.append(f"| {r[key]} | {r['faces']} | {r['layers']} | " + " | ".join(f2(t.get(s, 0.0)) for s in STAGES) +
                     f" | {f2(t['total'])} | {r['peak_mib']:.0f} |")
    return lines


def md_exponents(exps, label):
    return [f"| {label} | " + " | ".join(f"{exps[s]:.2f}" for s in STAGES + ["total"]) + " |"]


def md_scaling(sc):
    lines = ["Against faces: bunny.obj refined by n × n midpoint subdivision (n = " +
             ", ".join(str(n) for n in SUBDIVISIONS) + "; the same surface with n² as many faces), then "
             "bunny_large.stl (a finer scan of the same part):", ""]
    lines += md_runs(sc["faces"] + [sc["large"]], "file", "mesh")
    lines += ["", "Against layers: bunny.obj with process.tau0_mm = " + ", ".join(f"{t:g}" for t in TAU0_MM) + ":", ""]
    lines += md_runs(sc["layers"], "tau0", "τ0 mm")
    lines += ["", "Fitted exponents (least squares on log time against log size; time ~ size^exponent):", "",
              "| fit | " + " | ".join(STAGES + ["total"]) + " |", "|---|" + "---:|" * (len(STAGES) + 1)]
    lines += md_exponents(sc["face_exponents"], "faces, refinements")
    lines += md_exponents(sc["face_exponents_with_large"], "faces, refinements + bunny_large")
    lines += md_exponents(sc["layer_exponents"], "layers (τ0)")
    lines += ["", f"Fastest-growing stage (of those taking ≥ 5 % of the largest run): in faces **{sc['fastest_in_faces']}**, "
              f"in layers **{sc['fastest_in_layers']}**."]
    return lines


def md_breakdown(rows):
    lines = ["| variant | stage s: as it is / variant | CPU s of the command: as it is / variant | "
             "share of CPU the switched-off part took |", "|---|---|---|---:|"]
    for r in rows:
        lines.append(f"| {r['stage']} without {r['part']} (`{r['setting']}`) | {f2(r['full_s'])} / {f2(r['stage_s'])} | "
                     f"{f2(r['full_cpu_s'])} / {f2(r['cpu_s'])} | {100 * (1 - r['cpu_s'] / r['full_cpu_s']):.0f} % |")
    return lines


def md_kernels(rows):
    lines = ["| kernel | size | time per call | calls per s |", "|---|---|---:|---:|"]
    for r in rows:
        size = ", ".join(f"{int(r[k])} {k}" for k in ("faces", "triangles", "vertices") if k in r)
        per_s = r["per_s"] if r["per_s"] else (1.0 / (r["time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[r["unit"]]))
        lines.append(f"| {r['name']} | {size} | {r['time']:.3g} {r['unit']} | {per_s:,.0f} |")
    return lines


def md_targets(res):
    bunny = next((r for r in res["table1"] if r["file"] == "bunny.obj"), None)
    lines = []
    if bunny:
        t = bunny["timing_s"]
        verdict = "met" if t["total"] < BUNNY_TARGET_S else "**missed**"
        top = sorted(STAGES, key=lambda s: -t.get(s, 0.0))[:2]
        lines.append(f"- Bunny end to end under {BUNNY_TARGET_S:g} s: {verdict}, {f2(t['total'])} s "
                     f"({(693 + 208) / t['total']:.0f} × faster than the paper's 901 s; target > 150 ×). "
                     f"Largest stages: " + ", ".join(f"{s} {f2(t[s])} s" for s in top) + ".")
    if "scaling" in res:
        e = res["scaling"]["face_exponents"]["total"]
        verdict = "met" if e < FACE_EXPONENT_TARGET else "**missed**"
        lines.append(f"- Scaling exponent in faces under {FACE_EXPONENT_TARGET}: {verdict}, {e:.2f} (total, refinements); "
                     f"fastest-growing stage {res['scaling']['fastest_in_faces']} "
                     f"({res['scaling']['face_exponents'][res['scaling']['fastest_in_faces']]:.2f}).")
    return lines


def measured_notes(res):
    """Notes computed from the figures, so a re-run keeps them true."""
    notes = [f"- {res['load_note']} The runs took {sum(r['cpu_s'] for r in res['table1']):.0f} CPU s against "
             f"{sum(r['wall_s'] for r in res['table1']):.0f} wall s for Table 1 on {os.cpu_count()} cores: on an idle "
             "machine the wall time would be at most about the CPU time (less where stages use both cores)."]
    bunny = next((r for r in res["table1"] if r["file"] == "bunny.obj"), None)
    if bunny and bunny["timing_s"]["total"] >= BUNNY_TARGET_S:
        t = bunny["timing_s"]
        top = sorted(STAGES, key=lambda s: -t.get(s, 0.0))[:2]
        share = sum(t[s] for s in top) / t["total"]
        line = (f"- The bunny's {BUNNY_TARGET_S:g} s target is missed in {top[0]} ({f2(t[top[0]])} s) and {top[1]} "
                f"({f2(t[top[1]])} s), {100 * share:.0f} % of its {f2(t['total'])} s; its CPU time was {f2(bunny['cpu_s'])} s.")
        for b in res.get("breakdown", []):
            line += (f" {b['part'][0].upper() + b['part'][1:]} (`{b['setting']}` switches it off) takes "
                     f"{100 * (1 - b['cpu_s'] / b['full_cpu_s']):.0f} % of {b['stage']}'s CPU time.")
        notes.append(line)
    worse = [f"{r['file']} ({100 * r['ht']['curved']['fraction_above']:.1f} % curved, "
             f"{100 * r['ht']['planar']['fraction_above']:.1f} % planar)"
             for r in res["table1"] if r["ht"]["curved"]["fraction_above"] > 0.01]
    if worse:
        notes.append("- Curved layers keep more than 1 % of boundary points above HT 1.5 on: " + ", ".join(worse) +
                     ". The paper's Fig. 27 has its curved layers inside 1.5 except the Kitten.")
    if "scaling" in res:
        counts = [r["layers"] for r in res["scaling"]["faces"]]
        if max(counts) > 1.1 * min(counts):
            notes.append(f"- The refinements are the same surface, yet the slice stage makes {', '.join(map(str, counts))} "
                         "layers of them: its result depends on the input mesh's resolution (δ* by the heat method varies "
                         "by a few %, Eq. 10/11's layer choice amplifies it), so the fit in faces mixes mesh size with layer count.")
    notes.append("- PrusaSlicer's default profile prints 0.3 mm layers with a 0.4 mm nozzle, isolayer 0.3-1 mm layers "
                 "with a 1 mm nozzle: the time ratio compares the two tools as a user would run them, not equal work.")
    return notes


def machine():
    cpu = "unknown"
    with open("/proc/cpuinfo") as f:
        cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    return f"{os.cpu_count()} cores, {cpu}, {platform.system()} {platform.release()}"


def results_md(res):
    L = res["load"]
    out = ["# isolayer benchmark results", "",
           "Generated by `/usr/bin/python3 bench/run.py` (do not edit by hand; run it again). "
           "Raw figures: [bench/results.json](bench/results.json).", "",
           f"- Date: {res['date']}; machine: {res['machine']}; isolayer binaries: `{res['bin']}`; "
           f"PrusaSlicer {res['prusa_version']}.",
           "- Load averages (1, 5, 15 min) from `uptime`, before and after each part: " +
           "; ".join(f"{k} {v[0]} → {v[1]}" for k, v in L.items()) + ". " + res["load_note"],
           "- Models from `../shared/models`, default pipeline (`pipelines/default.toml`: τ0 = 0.5 mm, s_d = 1 mm, "
           "nozzle 1 mm). Times: wall seconds of one run per row, from each run's report.json; CPU s: user + system "
           "time of the whole run (all its processes and threads; with 2 cores idle it may exceed the wall time, "
           "under other load the wall time exceeds it); peak memory: "
           "GNU time's maximum resident set of the runner and its stage processes (the largest one).", "",
           "## Targets", ""] + md_targets(res) + [
           "", "## Table 1: computing time, against the paper", "",
           "Decomposition = field + contours + fill + harmonic + slice (the paper's curved layer decomposition); "
           "path + post = its printing path generation (here including G*-code and machine G-code with the "
           "replay check). The paper's PC: i7 6770k, 8 GB; its facet counts are its own meshes of the parts.", ""]
    out += md_table1(res["table1"])
    if "breakdown" in res:
        out += ["", "Where the bunny's two largest stages spend their time: each stage re-run alone on the Table 1 run "
                "(`isolayer run ... --only STAGE --force`), as it is and right after with one part switched off "
                "(`--set KEY=VALUE`); CPU s includes the runner's start-up (about 0.5 s):", ""]
        out += md_breakdown(res["breakdown"])
    out += ["", "## Fig. 27: HT ratio of curved against planar layers", "",
            "HT = δH/τ (Eq. 1) at layer boundary points; planar = planar slicing with as many layers. "
            "Above 1.5 a layer needs support.", ""] + md_fig27(res["table1"])
    out += ["", "## Against PrusaSlicer", "",
            "Debian's prusa-slicer, `prusa-slicer --export-gcode --support-material -o OUT MODEL` (default profile: "
            "0.4 mm nozzle, 0.3 mm layers, 1.75 mm filament, automatic supports), on the same model files, run "
            "right after isolayer in the same script. Support volume: filament extruded under its "
            "`;TYPE:Support material` and `;TYPE:Support material interface` comments × filament cross-section; "
            "isolayer's G*-code is read by the same parser (it has no support sections). PrusaSlicer's time "
            "is the whole command (start-up included); isolayer's is its whole pipeline, mesh to machine G-code.", ""]
    out += md_prusa(res["table1"], res["prusa"])
    if "scaling" in res:
        out += ["", "## Scaling", ""] + md_scaling(res["scaling"])
    out += ["", "## Micro-benchmarks (`isolayer-bench-kernels`, Google Benchmark)", ""] + md_kernels(res["kernels"])
    out += ["", "## Notes", ""] + measured_notes(res) + res["notes"]
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- main

def build(build_dir):
    if not os.path.isfile(os.path.join(build_dir, "build.ninja")) and not os.path.isfile(os.path.join(build_dir, "Makefile")):
        raise SystemExit(f"bench: {build_dir} is not a configured build; run tools/setup first")
    log(f"bench: cmake --build {build_dir} (benchmark targets)")
    subprocess.run(["cmake", "--build", build_dir, "-j2", "--target"] + TARGETS, check=True, stdout=subprocess.DEVNULL)


def measured(res, key, fn, *args):
    """Runs one part between two load readings."""
    before = load_average()
    value = fn(*args)
    res["load"][key] = (before, load_average())
    return value


def main():
    ap = argparse.ArgumentParser(prog="bench/run.py", description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build directory (default: build)")
    ap.add_argument("--models", default=os.path.join(ROOT, "..", "shared", "models"))
    ap.add_argument("--quick", action="store_true", help="two small models, no scaling: to try the script")
    ap.add_argument("--no-build", action="store_true", help="use the binaries as they are")
    ap.add_argument("--out", help="where RESULTS.md and bench/ go (default: docs; with --quick: a /tmp folder)")
    ap.add_argument("--note", action="append", default=[], help="a line for the Notes section (repeatable)")
    a = ap.parse_args()
    build_dir = os.path.abspath(a.build)
    if not a.no_build:
        build(build_dir)
    bin_dir = os.path.join(build_dir, "bin")
    docs = a.out or (os.path.join(tempfile.gettempdir(), "isolayer-bench-quick") if a.quick else os.path.join(ROOT, "docs"))
    img = os.path.join(docs, "bench")
    os.makedirs(img, exist_ok=True)
    models = QUICK_MODELS if a.quick else MODELS
    res = {"date": time.strftime("%Y-%m-%d %H:%M %Z"), "machine": machine(), "bin": os.path.relpath(bin_dir, ROOT),
           "prusa_version": prusa_version(), "load": {}, "notes": [f"- {n}" for n in a.note]}
    with tempfile.TemporaryDirectory(prefix="isolayer-bench-") as work:
        res["table1"] = measured(res, "table 1", table1, bin_dir, a.models, models, work, img)
        res["prusa"] = measured(res, "PrusaSlicer", prusa, a.models, models, work)
        if not a.quick:
            base = next(r for r in res["table1"] if r["file"] == "bunny.obj")
            res["breakdown"] = measured(res, "breakdown", breakdown, bin_dir, a.models, os.path.join(work, "bunny"))
            res["scaling"] = measured(res, "scaling", scaling, bin_dir, a.models, work, base)
        res["kernels"] = measured(res, "kernels", kernels, bin_dir)
    peak = max(max(v[0][0], v[1][0]) for v in res["load"].values())
    res["load_note"] = (f"The 1-minute load reached {peak:g} on {os.cpu_count()} cores: other work shared the machine, "
                        "so these times are inflated." if peak > 1.5 else "The machine was otherwise idle.")
    sc = res.get("scaling", {})
    for r in res["table1"] + sc.get("faces", []) + sc.get("layers", []) + ([sc["large"]] if sc else []):
        r.pop("gcode", None)  # a temporary path
    with open(os.path.join(img, "results.json"), "w") as f:
        json.dump(res, f, indent=1, sort_keys=True)
    with open(os.path.join(docs, "RESULTS.md"), "w") as f:
        f.write(results_md(res))
    log(f"bench: wrote {docs}/RESULTS.md and {img}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
