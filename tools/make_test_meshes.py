#!/usr/bin/python3
"""Writes the test meshes of geometry/ (SI metres), deterministically: running it again gives
byte-identical files.

  unit_cube.obj            cube of side 1 m centred at the origin, 12 triangles
  cylinder_r0.5_h1_n64.stl ASCII STL: cylinder of radius 0.5 m, height 1 m, axis z, centred at the
                           origin, 64 side segments, caps fanned from their centres (256 facets)
  icosphere_r1_s3.stl      binary STL: icosahedron on the unit sphere subdivided 3 times
                           (1280 facets, 642 vertices once welded); its header begins with "solid"
                           on purpose, as many binary exporters' do, to exercise the size-based
                           binary detection
  plate_irregular.obj      flat 1 m x 1 m plate in z = 0, centred at the origin, normal +z:
                           an irregular hub-ring-strip tessellation with skinny triangles and
                           vertices where 6 or more triangles meet (for grain-mesh contact tests)

Every triangle is wound counter-clockwise seen from outside (from +z for the plate). STL stores
float32, so the STL coordinates are rounded to float32 and the ASCII STL prints each as the
shortest decimal that reads back to the same value: the ASCII and binary forms of a mesh then
hold identical numbers.

Usage: /usr/bin/python3 tools/make_test_meshes.py [output_dir]   (default: geometry/)
"""
import math
import os
import random
import struct
import sys


def f32(x):
    """x rounded to the nearest float32 (as a Python float)."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normal(p0, p1, p2):
    n = cross(sub(p1, p0), sub(p2, p0))
    length = math.sqrt(dot(n, n))
    return (n[0] / length, n[1] / length, n[2] / length)


def signed_volume(vertices, triangles):
    """Sum of the signed tetrahedra (origin, p0, p1, p2): positive for outward winding."""
    return sum(dot(vertices[a], cross(vertices[b], vertices[c])) for a, b, c in triangles) / 6.0


def outward(vertices, triangles, centre=(0.0, 0.0, 0.0)):
    """Winds each triangle of a convex solid so its normal points away from `centre`."""
    out = []
    for a, b, c in triangles:
        p0, p1, p2 = vertices[a], vertices[b], vertices[c]
        mid = tuple((p0[k] + p1[k] + p2[k]) / 3.0 - centre[k] for k in range(3))
        out.append((a, b, c) if dot(cross(sub(p1, p0), sub(p2, p0)), mid) > 0 else (a, c, b))
    return out


def check_edges(triangles, closed):
    """Every edge used once in each direction (closed) or at most once per direction (open)."""
    directed = set()
    for t in triangles:
        for k in range(3):
            e = (t[k], t[(k + 1) % 3])
            assert e not in directed, "edge traversed twice in the same direction"
            directed.add(e)
    if closed:
        assert all((b, a) in directed for a, b in directed), "open edge in a closed mesh"
    return directed


def write_obj(path, vertices, triangles, comment):
    with open(path, "w") as f:
        for line in comment:
            f.write("# " + line + "\n")
        for p in vertices:
            f.write("v %r %r %r\n" % p)
        for a, b, c in triangles:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def write_ascii_stl(path, name, vertices, triangles):
    with open(path, "w") as f:
        f.write("solid %s\n" % name)
        for a, b, c in triangles:
            p = (vertices[a], vertices[b], vertices[c])
            f.write("  facet normal %r %r %r\n" % tuple(f32(x) for x in normal(*p)))
            f.write("    outer loop\n")
            for q in p:
                f.write("      vertex %r %r %r\n" % q)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid %s\n" % name)


def write_binary_stl(path, header, vertices, triangles):
    head = header.encode("ascii")[:80].ljust(80, b" ")
    with open(path, "wb") as f:
        f.write(head + struct.pack("<I", len(triangles)))
        for a, b, c in triangles:
            p = (vertices[a], vertices[b], vertices[c])
            f.write(struct.pack("<3f", *normal(*p)))
            for q in p:
                f.write(struct.pack("<3f", *q))
            f.write(struct.pack("<H", 0))


def cube():
    v = [(x - 0.5, y - 0.5, z - 0.5) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    # index = x + 2 y + 4 z; two triangles per face, wound outward below
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    t = []
    for a, b, c, d in quads:
        t += [(a, b, c), (a, c, d)]
    return v, outward(v, t)


def cylinder(radius, height, n):
    v = []
    for z in (-0.5 * height, 0.5 * height):
        for k in range(n):
            phi = 2.0 * math.pi * k / n
            v.append((f32(radius * math.cos(phi)), f32(radius * math.sin(phi)), f32(z)))
    bottom, top = len(v), len(v) + 1
    v += [(0.0, 0.0, f32(-0.5 * height)), (0.0, 0.0, f32(0.5 * height))]
    t = []
    for k in range(n):
        k1 = (k + 1) % n
        t += [(k, k1, n + k1), (k, n + k1, n + k)]  # side, outward
        t += [(bottom, k1, k), (top, n + k, n + k1)]  # caps, -z and +z
    return v, outward(v, t)


def icosphere(subdivisions):
    phi = (1.0 + math.sqrt(5.0)) / 2.0
    base = [(-1, phi, 0), (1, phi, 0), (-1, -phi, 0), (1, -phi, 0), (0, -1, phi), (0, 1, phi),
            (0, -1, -phi), (0, 1, -phi), (phi, 0, -1), (phi, 0, 1), (-phi, 0, -1), (-phi, 0, 1)]

    def unit(p):
        length = math.sqrt(dot(p, p))
        return (p[0] / length, p[1] / length, p[2] / length)

    v = [unit(p) for p in base]
    t = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    t = outward(v, t)
    for _ in range(subdivisions):
        midpoint = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint:
                pa, pb = v[a], v[b]
                v.append(unit(((pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2, (pa[2] + pb[2]) / 2)))
                midpoint[key] = len(v) - 1
            return midpoint[key]

        refined = []
        for a, b, c in t:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            refined += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        t = refined
    v = [tuple(f32(x) for x in p) for p in v]
    return v, outward(v, t)


def plate_irregular():
    """A hub fanned to an irregular ring, the ring stitched to an irregular boundary of the
    square by merging both by angle about the hub. Boundary points come in tight clusters (gaps
    of a few mm against ~0.4 m to the ring): the skinny triangles. The hub and the ring vertices
    are where 6 or more triangles meet."""
    rng = random.Random(20240611)
    hub = (-0.13, -0.09)
    ring = []
    for k in range(9):
        a = 2.0 * math.pi * (k + 0.35 * rng.random()) / 9.0
        r = 0.12 + 0.09 * rng.random()
        ring.append((round(hub[0] + r * math.cos(a), 6), round(hub[1] + r * math.sin(a), 6)))
    # perimeter parameter s in [0, 4): side k runs from corner k to corner k + 1, counter-clockwise
    s = set(float(k) for k in range(4))
    for k in range(4):
        s.update(round(k + rng.uniform(0.05, 0.95), 4) for _ in range(6))
    for c in (0.47, 1.81, 2.26, 3.62):  # clusters of nearly coincident boundary points
        s.update((c, c + 0.003, c + 0.007, c + 0.012))
    corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5)]

    def on_perimeter(u):
        k, f = int(u), u - int(u)
        a, b = corners[k], corners[k + 1]
        return (round(a[0] + f * (b[0] - a[0]), 6), round(a[1] + f * (b[1] - a[1]), 6))

    boundary = [on_perimeter(u) for u in sorted(s)]

    def angle(p):
        return math.atan2(p[1] - hub[1], p[0] - hub[0]) % (2.0 * math.pi)

    ring.sort(key=angle)
    a0 = angle(ring[0])
    offset = lambda p: (angle(p) - a0) % (2.0 * math.pi)
    start = min(range(len(boundary)), key=lambda j: offset(boundary[j]))
    boundary = boundary[start:] + boundary[:start]

    v2 = [hub] + ring + boundary
    nr, nb = len(ring), len(boundary)
    R = lambda i: 1 + i % nr
    B = lambda j: 1 + nr + j % nb
    t = [(0, R(i), R(i + 1)) for i in range(nr)]
    r_off = [offset(p) for p in ring] + [2.0 * math.pi]
    b_off = [offset(p) for p in boundary] + [2.0 * math.pi + offset(boundary[0])]
    i = j = 0
    while i < nr or j < nb:
        if j == nb or (i < nr and r_off[i + 1] < b_off[j + 1]):
            t.append((R(i), B(j), R(i + 1)))
            i += 1
        else:
            t.append((R(i), B(j), B(j + 1)))
            j += 1
    v = [(x, y, 0.0) for x, y in v2]

    # A proper tessellation of the square: every triangle counter-clockwise (seen from +z), the
    # surface a disk (V - E + F = 1) whose one boundary loop is the square's perimeter.
    def area(tri):
        p0, p1, p2 = (v[k] for k in tri)
        return 0.5 * cross(sub(p1, p0), sub(p2, p0))[2]

    assert all(area(x) > 0 for x in t)
    assert abs(sum(area(x) for x in t) - 1.0) < 1e-12
    directed = check_edges(t, closed=False)
    edges = {(min(a, b), max(a, b)) for a, b in directed}
    assert len(v) - len(edges) + len(t) == 1
    border = [(a, b) for a, b in directed if (b, a) not in directed]
    assert len(border) == nb and all(a >= 1 + nr for a, b in border)
    valence = [0] * len(v)
    for x in t:
        for k in x:
            valence[k] += 1
    return v, t, valence


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "geometry")
    os.makedirs(out, exist_ok=True)

    v, t = cube()
    check_edges(t, closed=True)
    assert abs(signed_volume(v, t) - 1.0) < 1e-15
    write_obj(os.path.join(out, "unit_cube.obj"), v, t,
              ["unit cube: side 1 m, centred at the origin, outward counter-clockwise winding",
               "written by tools/make_test_meshes.py"])

    v, t = cylinder(0.5, 1.0, 64)
    check_edges(t, closed=True)
    assert signed_volume(v, t) > 0
    write_ascii_stl(os.path.join(out, "cylinder_r0.5_h1_n64.stl"), "cylinder_r0.5_h1_n64", v, t)

    v, t = icosphere(3)
    check_edges(t, closed=True)
    assert len(t) == 1280 and len(v) == 642 and signed_volume(v, t) > 0
    write_binary_stl(os.path.join(out, "icosphere_r1_s3.stl"),
                     "solid icosphere_r1_s3: binary STL, unit sphere, icosahedron subdivided 3x",
                     v, t)

    v, t, valence = plate_irregular()
    write_obj(os.path.join(out, "plate_irregular.obj"), v, t,
              ["flat plate 1 m x 1 m in z = 0, centred at the origin, normal +z (counter-clockwise",
               "seen from +z); irregular tessellation: skinny triangles, vertices of valence up to %d"
               % max(valence),
               "written by tools/make_test_meshes.py"])


if __name__ == "__main__":
    main()
