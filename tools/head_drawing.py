#!/usr/bin/env python3
"""Side view of the printhead a pipeline file's [machine] section describes, as SVG.

    tools/head_drawing.py [PIPELINE.toml] [-o docs/printhead.svg]

Default: the built-in pipelines/default.toml. The view looks along the tool frame's -y axis
(x to the right, the nozzle axis z up, the tip at the origin): the solids as described (nozzle
cone, heater block, carriage), with their dimensions, and dashed the envelope the checks use
(common/machine/printhead.h: every solid swept about the nozzle axis, since the table's two
inverse-kinematics branches turn the head half a turn about it).
"""
import argparse
import math
import pathlib
import tomllib

HERE = pathlib.Path(__file__).resolve().parent.parent


def machine_section(path):
    with open(path, "rb") as f:
        return tomllib.load(f).get("machine", {})


def drawing(m):
    r0 = m["nozzle_tip_radius_mm"]
    L = m["nozzle_length_mm"]
    r1 = r0 + L * math.tan(math.radians(m["nozzle_half_angle_deg"]))
    solids, swept = [], []  # (name, polygon in mm), (z0, z1, radius)
    solids.append(("nozzle cone", [(-r0, 0), (r0, 0), (r1, L), (-r1, L)]))
    swept.append((0, L, r0, r1))
    dims = [(f"tip ⌀{2 * r0:g}", (0, -2.5)), (f"{m['nozzle_half_angle_deg']:g}°, {L:g} mm", (r1 + 1, L / 2))]
    if m.get("block", True):
        sx, sy, sz = m["block_size_mm"]
        cx, cy, cz = m["block_centre_mm"]
        solids.append(("heater block", [(cx - sx / 2, cz - sz / 2), (cx + sx / 2, cz - sz / 2),
                                        (cx + sx / 2, cz + sz / 2), (cx - sx / 2, cz + sz / 2)]))
        rb = math.hypot(abs(cx) + sx / 2, abs(cy) + sy / 2)
        swept.append((cz - sz / 2, cz + sz / 2, rb, rb))
        dims.append((f"block {sx:g} × {sy:g} × {sz:g}, centre ({cx:g}, {cy:g}, {cz:g})", (max(cx + sx / 2, rb) + 1, cz)))
    if m.get("carriage", True):
        rc = m["carriage_radius_mm"]
        z0, z1 = m["carriage_span_mm"]
        ox, oy = m["carriage_offset_mm"]
        solids.append(("carriage", [(ox - rc, z0), (ox + rc, z0), (ox + rc, z1), (ox - rc, z1)]))
        swept.append((z0, z1, rc + math.hypot(ox, oy), rc + math.hypot(ox, oy)))
        dims.append((f"carriage ⌀{2 * rc:g}, {z0:g} to {z1:g} mm", (ox + rc + 1, (z0 + z1) / 2)))
    return solids, swept, dims


def svg(solids, swept, dims):
    scale, margin = 8.0, 12.0  # px per mm, mm
    xs = [x for _, poly in solids for x, _ in poly] + [s * r for (_, _, a, b) in swept for r in (a, b) for s in (-1, 1)]
    zs = [z for _, poly in solids for _, z in poly] + [-4.0]
    x_lo, x_hi = min(xs) - margin, max(xs) + 6 * margin
    z_lo, z_hi = min(zs) - margin / 2, max(zs) + margin / 2
    width, height = (x_hi - x_lo) * scale, (z_hi - z_lo) * scale

    def p(x, z):
        return f"{(x - x_lo) * scale:.1f},{(z_hi - z) * scale:.1f}"

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
           f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="sans-serif" font-size="12">',
           '<rect width="100%" height="100%" fill="white"/>']
    fills = {"nozzle cone": "#e6a23c", "heater block": "#c0392b", "carriage": "#7f8c8d"}
    for name, poly in solids:
        pts = " ".join(p(x, z) for x, z in poly)
        out.append(f'<polygon points="{pts}" fill="{fills.get(name, "#999")}" fill-opacity="0.55" stroke="black"/>')
    for z0, z1, a, b in swept:  # the swept envelope, both sides of the axis
        pts = " ".join(p(x, z) for x, z in [(-a, z0), (a, z0), (b, z1), (-b, z1)])
        out.append(f'<polygon points="{pts}" fill="none" stroke="#2c3e50" stroke-dasharray="4 3"/>')
    out.append(f'<line x1="{p(0, -3).split(",")[0]}" y1="{p(0, -3).split(",")[1]}" x2="{p(0, z_hi).split(",")[0]}" '
               f'y2="{p(0, z_hi).split(",")[1]}" stroke="#2c3e50" stroke-dasharray="8 3 2 3"/>')
    out.append(f'<circle cx="{p(0, 0).split(",")[0]}" cy="{p(0, 0).split(",")[1]}" r="3" fill="black"/>')
    for text, (x, z) in dims:
        px, pz = p(x, z).split(",")
        out.append(f'<text x="{px}" y="{pz}">{text}</text>')
    px, pz = p(x_lo + 1, z_hi - 2).split(",")
    out.append(f'<text x="{px}" y="{pz}">printhead, tool frame, side view (x right, nozzle axis z up, tip at 0; mm); '
               'dashed: swept about the axis, as checked</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("pipeline", nargs="?", default=str(HERE / "pipelines" / "default.toml"))
    a.add_argument("-o", "--output", default=str(HERE / "docs" / "printhead.svg"))
    args = a.parse_args()
    pathlib.Path(args.output).write_text(svg(*drawing(machine_section(args.pipeline))), encoding="utf-8")


if __name__ == "__main__":
    main()
