#!/usr/bin/env python3
"""Writes the bad-input corpus, tests/data/bad/: one small mesh file per way a user's part
can be wrong, and tests/data/bad/cases.json, the manifest tests/test_bad_inputs.cpp runs.

Each case says what isolayer must do with the file: refuse it with exit status 2 and a
one-line message holding `message` (and leave no artefact), or accept it (`accepted`: the
inside-out box is reoriented, the quad OBJ triangulated) and write field.h5. Cases that
cannot live in git (a directory, an unreadable file) are listed with `make` and made by the
test at run time. `runner` marks the cases also run through `isolayer run`.

The files are written byte for byte from the solids below, so the corpus is reproducible:
run from the repository root,  python3 tools/make_bad_inputs.py  (check-only: --check).
"""
import json
import math
import os
import struct
import sys

OUT = os.path.join("tests", "data", "bad")

# ---------------------------------------------------------------------------- solids
# A soup is (points, polygons): points are (x, y, z) tuples, polygons zero-based index lists
# with outward (counter-clockwise seen from outside) order.


def quad_box(x0=0.0, y0=0.0, z0=0.0, sx=10.0, sy=10.0, sz=5.0):
    """An axis-aligned box as six outward quads: bottom, top, y = y0, x = x1, y = y1, x = x0."""
    x1, y1, z1 = x0 + sx, y0 + sy, z0 + sz
    pts = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
           (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
    return pts, quads


def triangulated(soup):
    pts, polys = soup
    return pts, [[f[0], f[k], f[k + 1]] for f in polys for k in range(1, len(f) - 1)]


def box(*args, **kwargs):
    return triangulated(quad_box(*args, **kwargs))


def together(a, b):
    n = len(a[0])
    return a[0] + b[0], a[1] + [[v + n for v in f] for f in b[1]]


def reversed_faces(soup):
    return soup[0], [list(reversed(f)) for f in soup[1]]


def cylinder(r=10.0, h=20.0, segments=16, rings=4):
    """A closed cylinder on z = 0: two centre points, `rings` + 1 circles of vertices."""
    pts = [(0.0, 0.0, 0.0), (0.0, 0.0, h)]
    for i in range(rings + 1):
        for k in range(segments):
            a = 2 * math.pi * k / segments
            pts.append((round(r * math.cos(a), 9), round(r * math.sin(a), 9), h * i / rings))
    ring = lambda i, k: 2 + i * segments + k % segments
    faces = [[0, ring(0, k + 1), ring(0, k)] for k in range(segments)]
    faces += [[1, ring(rings, k), ring(rings, k + 1)] for k in range(segments)]
    for i in range(rings):
        for k in range(segments):
            faces.append([ring(i, k), ring(i, k + 1), ring(i + 1, k + 1)])
            faces.append([ring(i, k), ring(i + 1, k + 1), ring(i + 1, k)])
    return pts, faces


def octahedron(r=10.0):
    """Standing on a vertex: no face is flat at the bottom."""
    pts = [(0, 0, 0), (r, 0, r), (0, r, r), (-r, 0, r), (0, -r, r), (0, 0, 2 * r)]
    faces = []
    for k in range(4):
        a, b = 1 + k, 1 + (k + 1) % 4
        faces.append([0, b, a])
        faces.append([5, a, b])
    return [tuple(float(c) for c in p) for p in pts], faces


def table_with_spike():
    """A 10 x 10 x 5 block whose flat underside (z = 2) is not the lowest face: a spike under
    it reaches z = 0. The underside is the square minus the spike's base triangle."""
    o = [(0, 0, 2), (10, 0, 2), (10, 10, 2), (0, 10, 2)]       # 0-3 underside corners
    t = [(4, 4, 2), (6, 4, 2), (5, 6, 2)]                       # 4-6 spike base
    top = [(0, 0, 7), (10, 0, 7), (10, 10, 7), (0, 10, 7)]     # 7-10
    apex = [(5, 5, 0)]                                          # 11
    pts = [tuple(float(c) for c in p) for p in o + t + top + apex]
    down = [[0, 4, 1], [1, 4, 5], [1, 5, 2], [2, 5, 6], [2, 6, 3], [3, 6, 4], [3, 4, 0]]
    spike = [[4, 11, 5], [5, 11, 6], [6, 11, 4]]
    walls = [[7, 8, 9], [7, 9, 10], [0, 1, 8], [0, 8, 7], [1, 2, 9], [1, 9, 8],
             [2, 3, 10], [2, 10, 9], [3, 0, 7], [3, 7, 10]]
    return pts, down + spike + walls


def house():
    """A house-shaped prism: pentagon ends, quad walls and roof, no triangle at all."""
    pts = [(0, 0, 0), (10, 0, 0), (10, 0, 6), (5, 0, 9), (0, 0, 6),
           (0, 8, 0), (10, 8, 0), (10, 8, 6), (5, 8, 9), (0, 8, 6)]
    polys = [[0, 1, 2, 3, 4], [5, 9, 8, 7, 6],
             [0, 5, 6, 1], [1, 6, 7, 2], [2, 7, 8, 3], [3, 8, 9, 4], [4, 9, 5, 0]]
    return [tuple(float(c) for c in p) for p in pts], polys


# ---------------------------------------------------------------------------- formats


def num(v):
    """Shortest exact text, as C's %.17g writes it ("10", "1e+12", "nan", "-inf")."""
    return "%.17g" % v


def xyz(p):
    return " ".join(num(c) for c in p)


def obj_text(soup):
    pts, polys = soup
    lines = ["# isolayer bad-input corpus"] + ["v " + xyz(p) for p in pts]
    lines += ["f " + " ".join(str(v + 1) for v in f) for f in polys]
    return "\n".join(lines) + "\n"


def off_text(soup):
    pts, polys = soup
    lines = ["OFF", "%d %d 0" % (len(pts), len(polys))] + [xyz(p) for p in pts]
    lines += [" ".join(str(x) for x in [len(f)] + f) for f in polys]
    return "\n".join(lines) + "\n"


def ply_text(soup, extra_vertex_property=None):
    """ASCII PLY; `extra_vertex_property` is (type, name, value) added to every vertex."""
    pts, polys = soup
    head = ["ply", "format ascii 1.0", "comment isolayer bad-input corpus", "element vertex %d" % len(pts),
            "property double x", "property double y", "property double z"]
    if extra_vertex_property:
        head.append("property %s %s" % extra_vertex_property[:2])
    head += ["element face %d" % len(polys), "property list uchar int vertex_indices", "end_header"]
    extra = " " + extra_vertex_property[2] if extra_vertex_property else ""
    body = [xyz(p) + extra for p in pts] + [" ".join(str(x) for x in [len(f)] + f) for f in polys]
    return "\n".join(head + body) + "\n"


def ascii_stl_text(soup):
    out = ["solid corpus"]
    pts, polys = soup
    for f in polys:
        out += ["  facet normal 0 0 0", "    outer loop"]
        out += ["      vertex " + xyz(pts[v]) for v in f]
        out += ["    endloop", "  endfacet"]
    return "\n".join(out + ["endsolid corpus"]) + "\n"


def binary_stl_bytes(soup, header=b"isolayer bad-input corpus", face_count=None):
    pts, polys = soup
    b = bytearray(header.ljust(80, b" "))
    b += struct.pack("<I", len(polys) if face_count is None else face_count)
    for f in polys:
        b += struct.pack("<3f", 0, 0, 0)
        for v in f:
            b += struct.pack("<3f", *pts[v])
        b += struct.pack("<H", 0)
    return bytes(b)


def moved(soup, dx, dy, dz):
    return [(x + dx, y + dy, z + dz) for x, y, z in soup[0]], soup[1]


def with_point(soup, index, point):
    pts = list(soup[0])
    pts[index] = point
    return pts, soup[1]


# ---------------------------------------------------------------------------- the corpus

CASES = []


def case(file, what, data, message=None, accepted=False, runner=False, make=None):
    """One corpus entry; `data` is bytes or text (None for a case made at run time)."""
    CASES.append({"file": file, "what": what, "status": 0 if accepted else 2, "message": message or "",
                  "accepted": accepted, "runner": runner, **({"make": make} if make else {})})
    if data is not None:
        CASES[-1]["bytes"] = data.encode() if isinstance(data, str) else data


def corpus():
    b = box()
    good_bin = binary_stl_bytes(b)
    # The file itself.
    case("empty.stl", "empty file", b"", "is empty", runner=True)
    case("empty.obj", "empty OBJ file", b"", "is empty")
    case("directory.stl", "a directory instead of a file", None, "is a directory", make="directory", runner=True)
    case("unreadable.stl", "a file its reader may not open (made at run time, chmod 000)", None, "cannot be read",
         make="unreadable")
    case("box.txt", "a mesh with the wrong extension", obj_text(b), "unknown mesh format '.txt'")
    case("box", "a mesh with no extension", obj_text(b), "no file extension")
    case("binary_named.obj", "a binary STL named .obj", good_bin, "is a binary STL, not an OBJ file")
    case("ascii_stl_named.ply", "an ASCII STL named .ply", ascii_stl_text(b), "is an ASCII STL, not a PLY file")
    # Damaged STL.
    case("truncated.stl", "binary STL cut off in its fifth face", good_bin[:84 + 50 * 5 + 17], "truncated binary STL",
         runner=True)
    case("header_only.stl", "binary STL shorter than its 84-byte header", good_bin[:50],
         "truncated binary STL (50 bytes)")
    case("count_too_big.stl", "binary STL whose face count exceeds its size", binary_stl_bytes(b, b"binary", 13),
         "header says 13 faces (734 bytes) but the file has 684 bytes")
    case("count_too_small.stl", "binary STL whose face count is below its size", binary_stl_bytes(b, b"binary", 11),
         "header says 11 faces (634 bytes) but the file has 684 bytes")
    case("huge_count.stl", "binary STL header claiming 4294967295 faces, no data",
         binary_stl_bytes(([], []), b"binary", 0xFFFFFFFF), "header says 4294967295 faces")
    case("no_faces.stl", "binary STL with a header and zero faces", binary_stl_bytes(([], [])), "contains no faces")
    text = ascii_stl_text(b).split("\n")
    case("garbage_lines.stl", "ASCII STL with a garbage line",
         "\n".join(text[:3] + ["this line is garbage"] + text[3:]), "ASCII STL syntax error on line 4")
    case("bad_number.stl", "ASCII STL with a word for a number",
         ascii_stl_text(b).replace("vertex 10 0 0", "vertex 10 0 zero", 1), "'zero' is not a number")
    half = ascii_stl_text(b)
    half = half[: half.rfind("\n", 0, len(half) // 2) + 1]
    case("ascii_truncated.stl", "ASCII STL cut off before endsolid", half, "truncated ASCII STL")
    case("ascii_quad.stl", "ASCII STL facet with four vertices", ascii_stl_text(quad_box()), "not a triangle mesh")
    case("random_bytes.stl", "bytes that are no STL at all",
         bytes((i * 131 + 7) % 256 for i in range(300)), "header says 2164095735 faces")
    # Huge counts with no data in the other formats.
    case("huge_count.off", "OFF header claiming 4e9 vertices and faces, no data", "OFF\n4000000000 4000000000 0\n",
         "the OFF header declares 4000000000 vertices and 4000000000 faces, more than the 28-byte file can hold")
    case("huge_count.ply", "binary PLY header claiming 4e9 vertices and faces, no data",
         "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n",
         "the PLY header declares more elements than the file holds")
    # Numbers.
    case("nan.stl", "binary STL with a NaN coordinate", binary_stl_bytes(with_point(b, 1, (math.nan, 0.0, 0.0))),
         "non-finite coordinate nan", runner=True)
    case("nan.obj", "OBJ with a NaN coordinate", obj_text(with_point(b, 6, (math.nan, 10.0, 5.0))),
         "non-finite coordinate nan at vertex 6")
    case("inf.obj", "OBJ with infinite coordinates", obj_text(with_point(b, 3, (0.0, math.inf, 0.0))),
         "non-finite coordinate inf at vertex 3")
    case("inf.stl", "ASCII STL with an infinite coordinate", ascii_stl_text(with_point(b, 2, (10.0, 10.0, -math.inf))),
         "non-finite coordinate -inf")
    case("overflow.obj", "OBJ with 1e999, which overflows to infinity",
         obj_text(b).replace("v 10 10 5", "v 10 1e999 5", 1), "non-finite")
    case("huge_1e12.obj", "a box 1e12 mm across", obj_text(box(sx=1e12, sy=1e12, sz=1e12)),
         "coordinate 1e+12 is beyond")
    case("far_1e12.stl", "a 10 mm box 1e12 mm from the origin", binary_stl_bytes(moved(b, 1e12, 1e12, 0.0)),
         "coordinate 1e+12 is beyond")
    # Topology.
    case("open.obj", "box with its top removed", obj_text((b[0], b[1][:2] + b[1][4:])), "not closed: 4 border edges",
         runner=True)
    cyl = cylinder()
    case("one_hole.stl", "cylinder with one wall triangle missing",
         binary_stl_bytes((cyl[0], cyl[1][:40] + cyl[1][41:])), "not closed: 3 border edges")
    case("single_triangle.stl", "a single triangle", binary_stl_bytes(([(0, 0, 0), (10, 0, 0), (0, 10, 0)], [[0, 1, 2]])),
         "not closed: 3 border edges")
    case("nonmanifold_edge.obj", "two boxes sharing one edge", obj_text(together(b, moved(b, 10, 10, 0))),
         "non-manifold edge (10, 10, ")
    case("nonmanifold_vertex.stl", "two boxes sharing one corner", binary_stl_bytes(together(b, moved(b, 10, 10, 5))),
         "non-manifold vertex at (10, 10, 5)")
    case("self_intersecting.obj", "box with a top corner pushed through its bottom",
         obj_text(with_point(b, 6, (3.0, 3.0, -4.0))), "self-intersecting")
    case("two_bodies.obj", "two boxes apart", obj_text(together(b, moved(b, 20, 0, 0))), "2 connected components")
    case("degenerate_only.obj", "faces with repeated corners only",
         obj_text(([(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (10.0, 10.0, 0.0), (0.0, 10.0, 0.0)], [[0, 0, 1], [1, 2, 2], [3, 3, 3]])),
         "zero volume")
    case("flat_pillow.off", "a closed square with no volume",
         off_text(([(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (10.0, 10.0, 0.0), (0.0, 10.0, 0.0)],
                   [[0, 1, 2], [0, 2, 3], [1, 0, 3], [1, 3, 2]])), "zero volume")
    case("missing_vertex.obj", "OBJ face referring to a vertex that is not there", obj_text(b) + "f 1 2 99\n",
         "refers to vertex 99 of 8")
    case("lines_only.obj", "OBJ with line elements and no faces",
         obj_text((b[0], [])) + "l 1 2\nl 2 3 4\nl 4 1\n", "not a triangle mesh: no faces")
    # Process planning.
    case("no_flat_base.obj", "an octahedron standing on a vertex", obj_text(octahedron()), "no flat base", runner=True)
    case("base_not_lowest.obj", "a flat underside above a spike that reaches lower", obj_text(table_with_spike()),
         "no flat base")
    case("too_tall.stl", "a column 500 mm tall, above the 400 mm build volume", binary_stl_bytes(box(sz=500.0)),
         "larger than the build volume")
    # Accepted, with a repair.
    case("inside_out.obj", "a box whose faces all face inwards (reoriented)", obj_text(reversed_faces(b)),
         "reoriented outwards", accepted=True, runner=True)
    case("quads_and_pentagons.obj", "an OBJ of quads and pentagons (triangulated)", obj_text(house()),
         "triangulated 7 polygons", accepted=True)
    case("extra_property.ply", "a PLY with a vertex property isolayer does not use (ignored)",
         ply_text(b, ("float", "confidence", "0.5")), "", accepted=True)
    case("unknown_type.ply", "a PLY with a property of an unknown type",
         ply_text(b, ("float128", "confidence", "0.5")), "unknown PLY property type 'float128' on line 8")
    case("no_end_header.ply", "a PLY header that never ends", ply_text(b).replace("end_header", "end_of_header"),
         "PLY header has no 'end_header' line")
    case("short_body.ply", "an ASCII PLY with fewer vertex lines than its header declares",
         ply_text(b).replace("element vertex 8", "element vertex 9"), "not a readable ply mesh")
    # Found by fuzzing (tools/fuzz): CGAL's PLY reader read past an empty element list.
    case("property_before_element.ply", "a PLY header with a property before any element",
         ply_text(b).replace("element vertex 8\n", "", 1).replace("element face 12", "element vertex 8\nelement face 12"),
         "PLY property before any element on line 4")
    # Found by fuzzing: a pentagon with three corners in a line triangulated into a broken
    # mesh on which the validation never ended.
    case("degenerate_pentagon.obj", "an OBJ whose pentagon has three corners in a line",
         obj_text(with_point(house(), 3, (5.0, 0.0, 0.0))), "a polygon could not be triangulated")
    case("bad_count.off", "an OFF header whose count is a word", off_text(b).replace("8 12 0", "eight 12 0"),
         "OFF header: 'eight' is not a count")


def main():
    check = "--check" in sys.argv[1:]
    corpus()
    manifest = []
    stale = []
    os.makedirs(OUT, exist_ok=True)
    for c in CASES:
        data = c.pop("bytes", None)
        manifest.append(c)
        if data is None:
            continue
        path = os.path.join(OUT, c["file"])
        old = open(path, "rb").read() if os.path.exists(path) else None
        if old != data:
            stale.append(path)
            if not check:
                with open(path, "wb") as f:
                    f.write(data)
    text = json.dumps({"description": "isolayer's bad-input corpus, written by tools/make_bad_inputs.py",
                       "cases": manifest}, indent=1, ensure_ascii=False) + "\n"
    mpath = os.path.join(OUT, "cases.json")
    if not os.path.exists(mpath) or open(mpath).read() != text:
        stale.append(mpath)
        if not check:
            with open(mpath, "w") as f:
                f.write(text)
    known = {c["file"] for c in manifest} | {"cases.json"}
    extra = sorted(set(os.listdir(OUT)) - known)
    if check and (stale or extra):
        print("make_bad_inputs: out of date: " + ", ".join(stale + extra), file=sys.stderr)
        return 1
    for e in extra:
        print("make_bad_inputs: not in the corpus (remove it): " + os.path.join(OUT, e), file=sys.stderr)
    print("make_bad_inputs: %d cases (%d files) in %s" % (len(manifest), len(manifest) - sum("make" in c for c in manifest),
                                                          OUT))
    return 0


if __name__ == "__main__":
    sys.exit(main())
