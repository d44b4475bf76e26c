#!/usr/bin/env python3
"""Writes the embedded demo part, data/demo/mushroom.stl: a small mushroom with a real overhang.

A stem (radius 5 mm, 12 mm tall) carries a cap of radius 13 mm whose flat underside
overhangs the stem by 8 mm all round, with a 2 mm rim and a 5 mm spherical dome on top
(19 mm in all). It is a solid of revolution of the profile below, 48 segments round, made
the way CAD and OpenSCAD export such parts: a fan of long thin triangles on each flat and
full-height slivers on each wall, which is what isolayer's remeshing is for.

Run from the repository root:  python3 tools/make_demo_part.py
"""
import math
import struct
import sys

SEGMENTS = 48
STEM_R, STEM_H = 5.0, 12.0
CAP_R, RIM_H, DOME_H = 13.0, 2.0, 5.0


def profile():
    """(r, z) points from the bottom pole up to the top pole; r = 0 marks a pole."""
    pts = [(0.0, 0.0), (STEM_R, 0.0), (STEM_R, STEM_H), (CAP_R, STEM_H), (CAP_R, STEM_H + RIM_H)]
    # Spherical dome through the rim circle and the apex.
    big_r = (CAP_R ** 2 + DOME_H ** 2) / (2 * DOME_H)
    zc = STEM_H + RIM_H + DOME_H - big_r
    a0 = math.asin((STEM_H + RIM_H - zc) / big_r)
    steps = 8
    for i in range(1, steps + 1):
        a = a0 + (math.pi / 2 - a0) * i / steps
        pts.append((0.0 if i == steps else big_r * math.cos(a), zc + big_r * math.sin(a)))
    return pts


def revolve(pts, n):
    verts, rings = [], []
    for r, z in pts:
        if r == 0.0:
            rings.append([len(verts)])
            verts.append((0.0, 0.0, z))
        else:
            rings.append(list(range(len(verts), len(verts) + n)))
            verts += [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), z) for k in range(n)]
    faces = []
    for i in range(len(pts) - 1):
        a_ring, b_ring = rings[i], rings[i + 1]
        for k in range(n):
            a0, a1 = a_ring[k % len(a_ring)], a_ring[(k + 1) % len(a_ring)]
            b0, b1 = b_ring[k % len(b_ring)], b_ring[(k + 1) % len(b_ring)]
            # Going up the profile and counter-clockwise about z, (a0, a1, b1) faces outwards.
            if a0 != a1:
                faces.append((a0, a1, b1))
            if b0 != b1:
                faces.append((a0, b1, b0))
    return verts, faces


def signed_volume(verts, faces):
    v = 0.0
    for a, b, c in faces:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = verts[a], verts[b], verts[c]
        v += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
    return v / 6.0


def write_binary_stl(path, verts, faces):
    with open(path, "wb") as out:
        out.write(b"isolayer demo part: mushroom (tools/make_demo_part.py)".ljust(80, b" "))
        out.write(struct.pack("<I", len(faces)))
        for a, b, c in faces:
            p, q, r = verts[a], verts[b], verts[c]
            u = [q[i] - p[i] for i in range(3)]
            w = [r[i] - p[i] for i in range(3)]
            nrm = (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])
            length = math.sqrt(sum(x * x for x in nrm)) or 1.0
            out.write(struct.pack("<3f", *(x / length for x in nrm)))
            for v in (p, q, r):
                out.write(struct.pack("<3f", *v))
            out.write(b"\0\0")


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "data/demo/mushroom.stl"
    verts, faces = revolve(profile(), SEGMENTS)
    if signed_volume(verts, faces) < 0:
        faces = [(a, c, b) for a, b, c in faces]
    write_binary_stl(path, verts, faces)
    print(f"{path}: {len(verts)} vertices, {len(faces)} faces, volume {signed_volume(verts, faces):.1f} mm^3")


if __name__ == "__main__":
    main()
