#!/usr/bin/python3
"""Plots of an isolayer run directory, as PNG files beside its artefacts.

    /usr/bin/python3 tools/plots.py DIR [-o OUTDIR] [-q]     (or: isolayer plots DIR, isolayer run ... --plots)

Writes, from what DIR holds:
  ht_histograms.png       HT ratios (Eq. 1) of the curved layers and of planar layers with as
                          many layers, side by side with the threshold and the fraction above
                          it (the paper's Fig. 27)                             needs slice.h5
  thickness_per_layer.png min, mean and max vertex thickness of each layer against the
                          printable range [tau_min, tau_max]                   needs slice.h5
  layers.png              the final curved layers, coloured by print order     needs slice.h5
  field.png               delta* (Eq. 2) as a colour map on the part           needs field.h5
Debian's python3-matplotlib and python3-h5py (hence /usr/bin/python3). Exit status 2 with
one line when DIR holds neither artefact.
"""
import argparse
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

DPI = 110


def text_attribute(f, name, default=""):
    v = f.attrs.get(name, default)
    return v.decode() if isinstance(v, bytes) else str(v)


def parameters(f):
    """The `params` attribute: one `section.key = value` a line."""
    out = {}
    for line in text_attribute(f, "params").splitlines():
        key, _, value = line.partition(" = ")
        try:
            out[key] = float(value)
        except ValueError:
            out[key] = value.strip('"')
    return out


QUIET = False


def save(fig, path):
    fig.savefig(path, dpi=DPI, metadata={"Software": None})  # no version stamp: same input, same bytes
    plt.close(fig)
    if not QUIET:
        print(path)


def ht_histograms(slice_h5, out):
    report = json.loads(text_attribute(slice_h5, "report", "{}"))
    threshold = report.get("ht", {}).get("threshold", 1.5)
    curved = slice_h5["curved/ht/data"][:]
    planar = slice_h5["planar/ht/data"][:]
    # Fig. 27's range; ratios beyond it are counted in the last bin, so outliers do not squeeze the rest.
    top = max(4.0, 2 * threshold)
    bins = np.linspace(0, top, 41)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), sharey=True)
    layer_count = report.get("layers", {}).get("count", len(slice_h5["curved/levels/delta"]))
    for ax, ht, name, colour in ((axes[0], curved, "curved", "#2a7ab0"), (axes[1], planar, "planar", "#c05a28")):
        above = float(np.mean(ht > threshold)) if len(ht) else 0.0
        ax.hist(np.clip(ht, 0, top), bins=bins, color=colour, weights=np.full(len(ht), 100.0 / max(len(ht), 1)))
        ax.axvline(threshold, color="k", linestyle="--", linewidth=1)
        ax.set_title(f"{name} layers ({layer_count}): {100 * above:.1f} % above {threshold:g}")
        beyond = float(np.mean(ht >= top)) if len(ht) else 0.0
        if beyond > 0:
            ax.annotate(f"{100 * beyond:.1f} % ≥ {top:g}", (top, 100 * beyond), textcoords="offset points", xytext=(-4, 4),
                        ha="right", fontsize=8)
        ax.set_xlabel("HT ratio δH/τ (Eq. 1)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("boundary points, %")
    fig.suptitle("HT ratio at layer boundaries, curved against planar (as Fig. 27)")
    fig.tight_layout()
    save(fig, os.path.join(out, "ht_histograms.png"))


def per_layer_thickness(slice_h5):
    """(order, min, mean, max) of vertex thickness per print position."""
    thickness = slice_h5["curved/mesh/thickness"][:]
    offsets = slice_h5["curved/mesh/vertices/offsets"][:]
    order = slice_h5["curved/patches/order"][:]
    rows = {}
    for p, k in enumerate(order):
        t = thickness[offsets[p]:offsets[p + 1]]
        if len(t):
            rows.setdefault(int(k), []).append(t)
    ks = sorted(rows)
    ts = [np.concatenate(rows[k]) for k in ks]
    return np.array(ks), np.array([t.min() for t in ts]), np.array([t.mean() for t in ts]), np.array([t.max() for t in ts])


def thickness_per_layer(slice_h5, out):
    p = parameters(slice_h5)
    k, lo, mean, hi = per_layer_thickness(slice_h5)
    fig, ax = plt.subplots(figsize=(9, 3.6))
    ax.fill_between(k + 1, lo, hi, color="#9ecae1", label="min – max")
    ax.plot(k + 1, mean, color="#08519c", marker=".", label="mean")
    for key, label in (("process.tau_min_mm", "τ_l"), ("process.tau_max_mm", "τ_u")):
        if isinstance(p.get(key), float):
            ax.axhline(p[key], color="k", linestyle="--", linewidth=1)
            ax.annotate(f"{label} = {p[key]:g} mm", (k.max() + 1 if len(k) else 1, p[key]), textcoords="offset points",
                        xytext=(0, 3), ha="right", fontsize=8, backgroundcolor="white")
    ax.set_xlabel("layer (print order)")
    ax.set_ylabel("thickness τ, mm")
    ax.set_title("Layer thickness per layer (vertex distance to what was printed before)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    save(fig, os.path.join(out, "thickness_per_layer.png"))


def equal_axes(ax, V):
    lo, hi = V.min(axis=0), V.max(axis=0)
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    for set_lim, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), centre):
        set_lim(c - half, c + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x, mm")
    ax.set_ylabel("y, mm")
    ax.set_zlabel("z, mm")


def surface(ax, V, F, values, cmap, shade=True):
    """Triangles coloured by a per-face value, lit by a fixed light so the shape reads."""
    tris = V[F]
    colours = plt.get_cmap(cmap)(plt.Normalize(values.min(), values.max())(values))
    if shade:
        n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
        light = np.array([0.4, -0.6, 0.7]) / np.linalg.norm([0.4, -0.6, 0.7])
        colours[:, :3] *= (0.55 + 0.45 * np.abs(n @ light))[:, None]
    ax.add_collection3d(Poly3DCollection(tris, facecolors=colours, edgecolors="none"))


def colourbar(fig, values, cmap, label):
    """The two 3D views side by side, a colour bar at the right (3D axes keep wide margins)."""
    fig.subplots_adjust(left=0.0, right=0.86, bottom=0.02, top=0.85, wspace=0.0)
    m = plt.cm.ScalarMappable(norm=plt.Normalize(values.min(), values.max()), cmap=cmap)
    fig.colorbar(m, cax=fig.add_axes([0.88, 0.15, 0.015, 0.65]), label=label)


def field_on_part(field_h5, out):
    V = field_h5["mesh/vertices"][:]
    F = field_h5["mesh/faces"][:]
    delta = field_h5["field/delta"][:]
    face_delta = delta[F].mean(axis=1)
    fig = plt.figure(figsize=(10, 4.6))
    for i, (elev, azim) in enumerate(((20, -60), (-20, -60))):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        surface(ax, V, F, face_delta, "viridis")
        equal_axes(ax, V)
        ax.view_init(elev=elev, azim=azim)
        ax.set_title("from above" if elev > 0 else "from below")
    colourbar(fig, face_delta, "viridis", "δ*, mm (distance to the base, Eq. 2)")
    fig.suptitle(f"Field δ* on the part ({len(F)} triangles, max {delta.max():.1f} mm)")
    save(fig, os.path.join(out, "field.png"))


def layers(slice_h5, out):
    V = slice_h5["curved/mesh/vertices/data"][:]
    faces = slice_h5["view/faces"][:]
    f_off = slice_h5["curved/mesh/faces/offsets"][:]
    order = slice_h5["curved/patches/order"][:]
    face_order = np.repeat(order, np.diff(f_off)).astype(float)
    fig = plt.figure(figsize=(10, 4.6))
    for i, (elev, azim, every) in enumerate(((20, -60, 1), (8, -60, 3))):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        keep = (face_order % every) == 0  # every third layer on the right, so the stack shows
        surface(ax, V, faces[keep], face_order[keep], "turbo")
        equal_axes(ax, V)
        ax.view_init(elev=elev, azim=azim)
        ax.set_title("all layers" if every == 1 else f"every {every}rd layer")
    colourbar(fig, face_order + 1, "turbo", "layer (print order)")
    fig.suptitle(f"Curved layers after Eq. 11 ({int(order.max()) + 1 if len(order) else 0} layers, {len(faces)} triangles)")
    save(fig, os.path.join(out, "layers.png"))


def main():
    ap = argparse.ArgumentParser(prog="plots.py", description="PNG plots of an isolayer run directory")
    ap.add_argument("dir", help="an isolayer run directory")
    ap.add_argument("-o", "--output", help="where to write the PNG files (default: DIR)")
    ap.add_argument("-q", "--quiet", action="store_true", help="do not list the files written")
    a = ap.parse_args()
    global QUIET
    QUIET = a.quiet
    out = a.output or a.dir
    slice_path, field_path = os.path.join(a.dir, "slice.h5"), os.path.join(a.dir, "field.h5")
    if not os.path.isdir(a.dir):
        print(f"plots: {a.dir}: no such directory", file=sys.stderr)
        return 2
    if not os.path.isfile(slice_path) and not os.path.isfile(field_path):
        print(f"plots: {a.dir}: holds neither slice.h5 nor field.h5", file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    if os.path.isfile(slice_path):
        with h5py.File(slice_path, "r") as f:
            ht_histograms(f, out)
            thickness_per_layer(f, out)
            layers(f, out)
    if os.path.isfile(field_path):
        with h5py.File(field_path, "r") as f:
            field_on_part(f, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
