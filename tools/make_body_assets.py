#!/usr/bin/python3
"""Writes the OSIRIS-REx body presets and the TAGSAM head's mesh, deterministically (running it
again gives byte-identical files; Python's standard library only):

  assets/bodies/tagsam_head.toml  the TAGSAM head (thesis Sec. 3.3.1.1, Fig. 3.1-3.2): 20 kg, six
                                  primitives ([shapes.primitives]) or one closed mesh
                                  ([shapes.mesh]); mass properties of the six surfaces
  geometry/tagsam_head.obj        that mesh: the six surfaces given a wall thickness, revolved
  assets/bodies/osiris_rex.toml   the spacecraft: 1,280 kg (thesis), the inertia tensor of a
                                  box-and-panels model, one outer shell of the bus's size
  assets/bodies/mascot.toml       Hayabusa2's MASCOT lander: ~10 kg, 0.3 x 0.3 x 0.2 m (ESA, JAXA),
                                  a sharp or rounded box
  geometry/mascot_box.obj, geometry/mascot_rounded.obj   those two boxes as closed meshes

Every number that is not from the thesis or a cited page is marked ASSUMED here and in the files.

Usage: /usr/bin/python3 tools/make_body_assets.py [output_root]   (default: the repository)
"""
import math
import os
import sys

# --- TAGSAM head (preset frame: origin at the centre of the bottom face, z up, metres) -------
HEAD_MASS = 20.0  # kg, thesis Sec. 3.3.1.1 ("The total mass of the TAGSAM is 20 kg")
OUTER_RADIUS = 0.15  # m, thesis Sec. 3.3.1.1 and Fig. 3.1: outer diameter ~30 cm
INNER_RADIUS = 0.075  # m, thesis Sec. 3.3.1.1 and Fig. 3.1: inner diameter ~15 cm
# ASSUMED: the thesis gives only the diameters, and no height or taper was found in the public
# pages searched (NASA/asteroidmission.org image captions, the TAGSAM abstract): the head is
# taken 10 cm tall, and the tapered cylinder narrows from 6.5 cm radius at the top (1 cm inside the inner cylinder) to
# 4.5 cm at the bottom.
HEIGHT = 0.10  # m, ASSUMED
TAPER_TOP_RADIUS = 0.065  # m, ASSUMED
TAPER_BOTTOM_RADIUS = 0.045  # m, ASSUMED
# The mesh gives each surface this thickness (inward, so the mesh's outside is the primitives'
# outer extent: radius OUTER_RADIUS, z from 0 to HEIGHT), which closes it.
WALL_THICKNESS = 0.004  # m
MESH_SEGMENTS = 64  # around the axis

# The six surfaces as segments (r0, z0) -> (r1, z1) of the (r, z) half-plane, revolved about z:
# name, wall type, segment. Cylinders and the cone are r(z); the disks are z = const.
HEAD_SURFACES = [
    ("outer", "cylinder", ((OUTER_RADIUS, 0.0), (OUTER_RADIUS, HEIGHT))),
    ("inner", "cylinder", ((INNER_RADIUS, 0.0), (INNER_RADIUS, HEIGHT))),
    ("taper", "cone", ((TAPER_BOTTOM_RADIUS, 0.0), (TAPER_TOP_RADIUS, HEIGHT))),
    ("bottom_ring", "disk", ((INNER_RADIUS, 0.0), (OUTER_RADIUS, 0.0))),
    ("taper_bottom", "disk", ((0.0, 0.0), (TAPER_BOTTOM_RADIUS, 0.0))),
    ("top", "disk", ((0.0, HEIGHT), (OUTER_RADIUS, HEIGHT))),
]

# Gauss-Legendre nodes and weights on [0, 1], 3 points: exact for polynomials of degree <= 5.
# Along a segment r and z are linear in u, and every integrand below is a cubic.
_GL_NODES = (0.5 - math.sqrt(0.15), 0.5, 0.5 + math.sqrt(0.15))
_GL_WEIGHTS = (5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0)


def surface_integrals(segment):
    """Area, first moment in z and the two moments of inertia about the frame's origin, per unit
    areal density, of the surface of revolution swept by `segment` ((r0, z0), (r1, z1)) about z:
    dA = 2 pi r L du for u in [0, 1] along a segment of length L, and for a ring of radius r at
    height z, I_zz = r^2 dm and I_xx = (r^2 / 2 + z^2) dm (perpendicular and parallel axes).
    Returns (area m^2, integral z dA m^3, I_xx / sigma m^4, I_zz / sigma m^4)."""
    (r0, z0), (r1, z1) = segment
    length = math.hypot(r1 - r0, z1 - z0)
    area = first = ixx = izz = 0.0
    for u, w in zip(_GL_NODES, _GL_WEIGHTS):
        r = r0 + (r1 - r0) * u
        z = z0 + (z1 - z0) * u
        da = 2.0 * math.pi * r * length * w
        area += da
        first += z * da
        ixx += (0.5 * r * r + z * z) * da
        izz += r * r * da
    return area, first, ixx, izz


def shell_mass_properties(segments, mass):
    """Mass properties of `mass` spread with uniform areal density over the surfaces of
    revolution `segments`: (centre of mass z m, I_xx = I_yy about the centre of mass kg m^2,
    I_zz kg m^2, areal density kg/m^2). The axis of symmetry is z, so the tensor is diagonal."""
    parts = [surface_integrals(s) for s in segments]
    area = sum(p[0] for p in parts)
    sigma = mass / area
    zc = sum(p[1] for p in parts) / area
    ixx_origin = sigma * sum(p[2] for p in parts)
    izz = sigma * sum(p[3] for p in parts)
    return zc, ixx_origin - mass * zc * zc, izz, sigma


# --- the closed mesh: the thickened surfaces' cross-section, revolved --------------------------


def head_cross_section():
    """The solid's (r, z) cross-section as loops: the outline (counter-clockwise) and the two
    enclosed cavities (clockwise), each thin wall WALL_THICKNESS thick, inward of its surface
    (the taper's wall measured along r). Points with r = 0 lie on the axis."""
    t = WALL_THICKNESS
    R, ri, h = OUTER_RADIUS, INNER_RADIUS, HEIGHT
    rb, rt = TAPER_BOTTOM_RADIUS, TAPER_TOP_RADIUS

    def taper_out(z):  # the taper's surface
        return rb + (rt - rb) * z / h

    outline = [
        (0.0, 0.0),
        (rb, 0.0),  # the taper's bottom disk, then up the taper to under the top disk
        (taper_out(h - t), h - t),
        (ri, h - t),  # the gap between the taper and the inner cylinder is open below
        (ri, 0.0),
        (R, 0.0),  # the bottom ring
        (R, h),  # the outer cylinder
        (0.0, h),  # the top disk
    ]
    inside_taper = [  # closed by the taper's bottom disk and the top disk
        (0.0, t),
        (0.0, h - t),
        (taper_out(h - t) - t, h - t),
        (taper_out(t) - t, t),
    ]
    between_cylinders = [  # closed by the bottom ring and the top disk
        (ri + t, t),
        (ri + t, h - t),
        (R - t, h - t),
        (R - t, t),
    ]
    return [outline, inside_taper, between_cylinders]


def signed_area(loop):
    return 0.5 * sum(
        a[0] * b[1] - b[0] * a[1] for a, b in zip(loop, loop[1:] + loop[:1])
    )


def revolve(loops, segments):
    """A closed triangle mesh from (r, z) loops revolved about z: a ring of `segments` vertices
    for each loop point off the axis, one vertex for a point on it. A counter-clockwise loop
    bounds solid on its left (in r, z), so its triangles face away from that solid."""
    vertices, triangles = [], []
    angles = [2.0 * math.pi * k / segments for k in range(segments)]
    for loop in loops:
        rings = []
        for r, z in loop:
            if r == 0.0:
                rings.append([len(vertices)] * segments)
                vertices.append((0.0, 0.0, z))
            else:
                rings.append(list(range(len(vertices), len(vertices) + segments)))
                vertices.extend((r * math.cos(a), r * math.sin(a), z) for a in angles)
        for i in range(len(loop)):
            j = (i + 1) % len(loop)
            a_on_axis, b_on_axis = loop[i][0] == 0.0, loop[j][0] == 0.0
            if a_on_axis and b_on_axis:
                continue  # along the axis: no surface
            ra, rb = rings[i], rings[j]
            for k in range(segments):
                n = (k + 1) % segments
                # quad ra[k], ra[n], rb[n], rb[k]: going from loop point i to j, with the angle
                # increasing; its normal is (dz, -dr) in (r, z), the right of the loop's direction
                if not a_on_axis:
                    triangles.append((ra[k], ra[n], rb[n]))
                if not b_on_axis:
                    triangles.append((ra[k], rb[n], rb[k]))
    return vertices, triangles


def mesh_volume(vertices, triangles):
    """Signed volume (divergence theorem): positive when every triangle faces outward."""
    v = 0.0
    for a, b, c in triangles:
        p, q, r = vertices[a], vertices[b], vertices[c]
        v += (
            p[0] * (q[1] * r[2] - q[2] * r[1])
            - p[1] * (q[0] * r[2] - q[2] * r[0])
            + p[2] * (q[0] * r[1] - q[1] * r[0])
        )
    return v / 6.0


def head_mesh():
    loops = head_cross_section()
    assert signed_area(loops[0]) > 0 and all(signed_area(l) < 0 for l in loops[1:])
    vertices, triangles = revolve(loops, MESH_SEGMENTS)
    # Pappus: the volume of revolution is 2 pi times the first moment of the cross-section's area
    # about the axis; the polygon's rings are inscribed, so the mesh holds a little less.
    pappus = 0.0
    for loop in loops:
        for (r0, z0), (r1, z1) in zip(loop, loop[1:] + loop[:1]):
            pappus += (r0 * r0 + r0 * r1 + r1 * r1) * (z1 - z0)
    pappus = 2.0 * math.pi * pappus / 6.0
    volume = mesh_volume(vertices, triangles)
    inscribed = (MESH_SEGMENTS / (2 * math.pi)) * math.sin(2 * math.pi / MESH_SEGMENTS)
    assert abs(volume - pappus * inscribed) < 1e-12, (volume, pappus * inscribed)
    return vertices, triangles, volume


def obj_text(vertices, triangles, header):
    lines = ["# " + line for line in header]
    lines += ["v %r %r %r" % v for v in vertices]
    lines += ["f %d %d %d" % (a + 1, b + 1, c + 1) for a, b, c in triangles]
    return "\n".join(lines) + "\n"


def g(x):
    """A number as TOML, shortest round-trip form."""
    return repr(float(x))


def head_preset():
    zc, ixx, izz, sigma = shell_mass_properties([s for _, _, s in HEAD_SURFACES], HEAD_MASS)
    walls = []
    for name, kind, ((r0, z0), (r1, z1)) in HEAD_SURFACES:
        w = ["[[shapes.primitives.walls]]", 'name = "%s"' % name, 'type = "%s"' % kind]
        if kind in ("cylinder", "cone"):
            w += [
                "base_center = [0.0, 0.0, %s]" % g(z0),
                "axis = [0.0, 0.0, 1.0]",
                "radius = %s" % g(r0),
            ]
            if kind == "cone":
                w.append("radius_top = %s" % g(r1))
            w.append("height = %s" % g(z1 - z0))
        else:
            w += [
                "center = [0.0, 0.0, %s]" % g(z0),
                "normal = [0.0, 0.0, 1.0]",
                "radius = %s" % g(r1),
            ]
            if r0 > 0:
                w.append("inner_radius = %s" % g(r0))
        walls.append("\n".join(w))
    return f"""# The OSIRIS-REx TAGSAM head as a body preset ([[bodies]] preset = "tagsam_head"): thesis
# Sec. 3.3.1.1 and Fig. 3.1-3.2, six primitives (three cylinders, one of them tapered, and three
# disks) or the same head as one closed mesh. Written by tools/make_body_assets.py (edit the
# numbers there and run it again; a test checks that this file is what it writes).
#
# Frame: origin at the centre of the head's bottom face, z up (a scenario's position places the
# head by its lowest point). Metres, kilograms.
#   outer cylinder   radius {g(OUTER_RADIUS)} m (thesis: outer diameter ~30 cm)
#   inner cylinder   radius {g(INNER_RADIUS)} m (thesis: inner diameter ~15 cm)
#   height           {g(HEIGHT)} m (ASSUMED: the thesis gives no height and none was found in the
#                    public pages searched)
#   tapered cylinder inside the inner one, radius {g(TAPER_TOP_RADIUS)} m at the top to
#                    {g(TAPER_BOTTOM_RADIUS)} m at the bottom (ASSUMED: the thesis says only that
#                    it "tapers downwards")
#   disks            a ring closing the bottom gap between the outer and inner cylinders, one
#                    closing the bottom of the tapered cylinder, one over the top of both
#
# Mass properties: the thesis' 20 kg spread with a uniform areal density over the six surfaces
# ({g(sigma)} kg/m^2); centre of mass and moments by exact (3-point Gauss-Legendre) integration
# over each surface of revolution (tools/make_body_assets.py, shell_mass_properties). The head
# is symmetric about z, so the tensor is diagonal in this frame.
description = "OSIRIS-REx TAGSAM head, thesis Sec. 3.3.1.1: 20 kg, outer/inner diameter 30/15 cm, height 10 cm assumed"
mass = {g(HEAD_MASS)}  # kg, thesis Sec. 3.3.1.1
centre_of_mass = [0.0, 0.0, {g(zc)}]  # m, on the axis, from the six surfaces
principal_moments = [{g(ixx)}, {g(ixx)}, {g(izz)}]  # kg m^2 about the centre of mass
default_shape = "primitives"

# The six primitives of the thesis (Fig. 3.2).
[shapes.primitives]
description = "three cylinders (one tapered: a cone wall) and three disks (one a ring), thesis Fig. 3.2"

{chr(10).join(w + chr(10) for w in walls)}
# The same six surfaces as one closed solid: each given a {g(WALL_THICKNESS)} m wall, inward, and
# revolved in {MESH_SEGMENTS} segments (geometry/tagsam_head.obj). Its outside spans radius
# {g(OUTER_RADIUS)} m and z from 0 to {g(HEIGHT)} m, as the primitives do; the two spaces the disks
# close (inside the tapered cylinder, between the two cylinders) are cavities inside it.
[shapes.mesh]
description = "geometry/tagsam_head.obj: the six surfaces {g(1e3 * WALL_THICKNESS)} mm thick, {MESH_SEGMENTS} segments around"

[[shapes.mesh.walls]]
name = "mesh"
type = "mesh"
file = "geometry/tagsam_head.obj"
"""


# --- OSIRIS-REx: box and panels ---------------------------------------------------------------
SPACECRAFT_MASS = 1280.0  # kg, thesis Sec. 3.3.1.1 ("a 1,280 kg sphere")
# NASA GSFC Scientific Visualization Studio, animation 20258 (svs.gsfc.nasa.gov): "The spacecraft
# bus measures 3.2 meters high by 2.4 meters wide ... With its solar arrays deployed, the
# spacecraft spans 6.2 meters in length", and TAGSAM is "a 3.4-meter-long, folding arm".
BUS_WIDTH = 2.4  # m, x and y
BUS_HEIGHT = 3.2  # m, z
ARRAY_SPAN = 6.2  # m, tip to tip along y
ARM_LENGTH = 3.4  # m
# ASSUMED (no published mass properties found): two solar-array wings of 40 kg each, thin plates
# 2.2 m wide (x) reaching from the bus's sides to the span's tips at the bus's mid-height; the
# rest of the mass a uniform box of the bus's size. No published number backs the split.
ARRAY_MASS = 40.0  # kg per wing, ASSUMED
ARRAY_WIDTH = 2.2  # m, ASSUMED


def box_and_panels_inertia():
    """(I_xx, I_yy, I_zz) in kg m^2 about the centre of mass (the bus's centre: the model is
    mirror-symmetric in x, y and z, so the products of inertia vanish). A uniform box a x b x c:
    I_xx = m (b^2 + c^2) / 12; a thin plate of sides w (x) and l (y) at distance d along y:
    I_xx = m (l^2 / 12 + d^2), I_yy = m w^2 / 12, I_zz = m ((w^2 + l^2) / 12 + d^2)."""
    bus = SPACECRAFT_MASS - 2 * ARRAY_MASS
    a = b = BUS_WIDTH
    c = BUS_HEIGHT
    length = (ARRAY_SPAN - BUS_WIDTH) / 2
    d = BUS_WIDTH / 2 + length / 2
    w = ARRAY_WIDTH
    m = 2 * ARRAY_MASS
    ixx = bus * (b * b + c * c) / 12 + m * (length * length / 12 + d * d)
    iyy = bus * (a * a + c * c) / 12 + m * w * w / 12
    izz = bus * (a * a + b * b) / 12 + m * ((w * w + length * length) / 12 + d * d)
    return ixx, iyy, izz


def spacecraft_preset():
    ixx, iyy, izz = box_and_panels_inertia()
    bus = SPACECRAFT_MASS - 2 * ARRAY_MASS
    return f"""# The OSIRIS-REx spacecraft as a body preset ([[bodies]] preset = "osiris_rex"). Written by
# tools/make_body_assets.py (edit the numbers there and run it again).
#
# Frame: origin at the centre of mass, which the model puts at the bus's centre; z along the
# bus's {g(BUS_HEIGHT)} m height, the solar arrays along y. Metres, kilograms.
#
# Mass {g(SPACECRAFT_MASS)} kg: the thesis' spacecraft (Sec. 3.3.1.1, "a 1,280 kg sphere").
# Size: NASA GSFC Scientific Visualization Studio, animation 20258: the bus is {g(BUS_HEIGHT)} m high
# and {g(BUS_WIDTH)} m wide, the deployed solar arrays span {g(ARRAY_SPAN)} m.
# Inertia: no published mass properties were found, so the tensor is that of a model (ASSUMED):
# a uniform {g(BUS_WIDTH)} x {g(BUS_WIDTH)} x {g(BUS_HEIGHT)} m box of {g(bus)} kg plus two {g(ARRAY_MASS)} kg
# solar-array wings, thin plates {g(ARRAY_WIDTH)} m wide reaching {g((ARRAY_SPAN - BUS_WIDTH) / 2)} m
# from the bus's sides at its mid-height (tools/make_body_assets.py, box_and_panels_inertia). The
# model is mirror-symmetric, so the products of inertia are zero in this frame.
#
# TAGSAM arm: {g(ARM_LENGTH)} m long (NASA GSFC SVS 20258: "a 3.4-meter-long, folding arm"). ASSUMED
# for a scenario: the arm hangs straight down from the centre of the bus's bottom face,
# (0, 0, {g(-BUS_HEIGHT / 2)}) in this frame, so with the spacecraft's position P the arm's lower end
# (the top of the head, where a prismatic joint's anchor goes) lies at
# P + (0, 0, {g(-BUS_HEIGHT / 2 - ARM_LENGTH)}).
#
# One wall: the body needs one, and in a TAG it stays metres above the bed. A sphere of the bus's
# half height (side "outer"), so grains that do reach it meet the bus's extent.
description = "OSIRIS-REx spacecraft: 1,280 kg (thesis), bus 2.4 x 2.4 x 3.2 m with a 6.2 m solar-array span, inertia of a box-and-panels model"
mass = {g(SPACECRAFT_MASS)}  # kg, thesis Sec. 3.3.1.1
centre_of_mass = [0.0, 0.0, 0.0]  # m: the frame's origin
inertia = [{g(ixx)}, 0.0, 0.0,
           0.0, {g(iyy)}, 0.0,
           0.0, 0.0, {g(izz)}]  # kg m^2 about the centre of mass, row by row (box-and-panels model)

[[walls]]
name = "bus"
type = "shell"
center = [0.0, 0.0, 0.0]
radius = {g(BUS_HEIGHT / 2)}  # m, half the bus's height
side = "outer"
"""


# --- MASCOT (Hayabusa2's lander): a box, sharp or with rounded edges ---------------------------
# ESA, "AIM MASCOT-2 Asteroid Lander Concept Design" (nebula.esa.int): MASCOT is "lightweight
# (~10 kg) and compact (0.3 x 0.3 x 0.2 m3)"; JAXA's Hayabusa2 project gives the same cuboid and
# mass. Thesis Ch. 6.2.1 calls it cube-shaped and gives no figures.
MASCOT_MASS = 10.0  # kg
MASCOT_SIZE = (0.30, 0.30, 0.20)  # m, x, y, z
MASCOT_EDGE_RADIUS = 0.01  # m, of the rounded shape's edges and corners: ASSUMED
MASCOT_ARC_SEGMENTS = 4  # per 45 degrees of a rounded edge


def box_axis_nodes(h, r, k):
    """Coordinates along one axis of the box grid, -h .. h: the flat part between -(h - r) and
    h - r, and in each rounded band the points that map to the arc at angles 45 j / k degrees."""
    hi = h - r
    band = [hi + r * math.tan(math.radians(45.0 * j / k)) for j in range(1, k + 1)] if r > 0 else []
    return [-x for x in reversed(band)] + [-hi, hi] + band


def rounded_box_mesh(size, r, k):
    """A closed box of the given size, centred at the origin, its edges and corners rounded with
    radius r (r = 0: sharp, 12 triangles): each face's grid point p moves to the point of the
    inner box q = clamp(p) plus r along p - q (the box is the inner box swept by a sphere)."""
    h = [0.5 * s for s in size]
    inner = [x - r for x in h]
    nodes = [box_axis_nodes(h[a], r, k) for a in range(3)]
    vertices, index, triangles = [], {}, []

    def vertex(p):
        key = tuple(round(c, 12) for c in p)
        if key not in index:
            q = [max(-inner[a], min(inner[a], p[a])) for a in range(3)]
            d = [p[a] - q[a] for a in range(3)]
            n = math.sqrt(sum(c * c for c in d))
            index[key] = len(vertices)
            vertices.append(tuple(q[a] + (r * d[a] / n if r > 0 else d[a]) for a in range(3)))
        return index[key]

    for axis in range(3):
        for sign in (-1.0, 1.0):
            u, v = (axis + 1) % 3, (axis + 2) % 3  # (u, v, axis) right-handed
            grid = []
            for x in nodes[u]:
                row = []
                for y in nodes[v]:
                    p = [0.0, 0.0, 0.0]
                    p[axis], p[u], p[v] = sign * h[axis], x, y
                    row.append(vertex(p))
                grid.append(row)
            for i in range(len(nodes[u]) - 1):
                for j in range(len(nodes[v]) - 1):
                    a, b, c, d = grid[i][j], grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]
                    # each cell cut along the diagonal that points away from the face's centre,
                    # so that the mesh has the box's mirror symmetries (no products of inertia)
                    xm = nodes[u][i] + nodes[u][i + 1]
                    ym = nodes[v][j] + nodes[v][j + 1]
                    cell = [(a, b, c), (a, c, d)] if xm * ym >= 0 else [(a, b, d), (b, c, d)]
                    # outward: counter-clockwise seen from outside
                    triangles += cell if sign > 0 else [(t[0], t[2], t[1]) for t in cell]
    return vertices, triangles, mesh_volume(vertices, triangles)


def corner_down_rotation(size):
    """Axis and angle (rad) of the least rotation that takes the corner (+a, +b, -c)/2 of a box
    straight below its centre: u = corner / |corner| onto -z, about u x (-z)."""
    a, b, c = size
    u = (a / 2, b / 2, -c / 2)
    n = math.sqrt(sum(x * x for x in u))
    u = tuple(x / n for x in u)
    axis = (-u[1], u[0], 0.0)  # u x (0, 0, -1)
    m = math.hypot(axis[0], axis[1])
    return tuple(x / m for x in axis), math.acos(-u[2])


def mascot_attitudes():
    """The four pre-impact attitudes of thesis Fig. 6.1, as [attitudes.NAME] tables."""
    a, b, c = MASCOT_SIZE
    axis, angle = corner_down_rotation(MASCOT_SIZE)
    rows = [
        ("flat", "a 0.3 x 0.3 m face first", (1.0, 0.0, 0.0), 0.0),
        # the edge (y, z) = (-b, -c)/2 turned about x to straight below the centre
        ("edge_parallel", "the edge along x (the motion) first, straight below the centre",
         (1.0, 0.0, 0.0), math.atan2(b / 2, c / 2)),
        # the edge (x, z) = (+a, -c)/2 turned about y to straight below the centre
        ("edge_perpendicular", "the leading edge along y (across the motion) first, straight "
         "below the centre", (0.0, 1.0, 0.0), math.atan2(a / 2, c / 2)),
        ("corner", "the corner (+x, +y, -z) first, straight below the centre", axis, angle),
    ]
    out = []
    for name, what, ax, an in rows:
        out.append(f"""[attitudes.{name}]
description = "{what}"
rotation_axis = [{g(ax[0])}, {g(ax[1])}, {g(ax[2])}]
rotation_angle = {g(an)}  # rad
""")
    return "\n".join(out)


def mascot_preset(volume_box, volume_rounded, triangles_rounded):
    a, b, c = MASCOT_SIZE
    m = MASCOT_MASS
    moments = (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
    return f"""# Hayabusa2's MASCOT lander as a body preset ([[bodies]] preset = "mascot"). Written by
# tools/make_body_assets.py (edit the numbers there and run it again; a test checks that this
# file is what it writes).
#
# Frame: origin at the box's centre, which is its centre of mass; x and y along the 0.3 m sides, z
# along the 0.2 m side. Metres, kilograms.
#
# Size and mass: ESA, "AIM MASCOT-2 Asteroid Lander Concept Design" (nebula.esa.int): "~10 kg",
# "0.3 x 0.3 x 0.2 m3"; JAXA's Hayabusa2 project gives the same. Thesis Ch. 6.2.1 calls it
# cube-shaped. Grott et al. (2021, Planet. Space Sci. 200, 105200): released 41 m above Ryugu,
# it fell for 5 min 51 s and bounced for ~11 min 3 s before it came to rest.
# Inertia: no published tensor was found, so the moments are a uniform solid box's (ASSUMED):
# m (b^2 + c^2) / 12 and so on.
description = "Hayabusa2 MASCOT lander: ~10 kg, 0.3 x 0.3 x 0.2 m (ESA, JAXA); inertia of a uniform box (assumed)"
mass = {g(m)}  # kg
centre_of_mass = [0.0, 0.0, 0.0]  # m: the box's centre
principal_moments = [{g(moments[0])}, {g(moments[1])}, {g(moments[2])}]  # kg m^2, uniform box (ASSUMED)
default_shape = "box"

# The sharp box, 12 triangles (geometry/mascot_box.obj, volume {g(volume_box)} m^3).
[shapes.box]
description = "geometry/mascot_box.obj: the 0.3 x 0.3 x 0.2 m box, sharp edges"

[[shapes.box.walls]]
name = "box"
type = "mesh"
file = "geometry/mascot_box.obj"

# The same box with its edges and corners rounded, radius {g(MASCOT_EDGE_RADIUS)} m (ASSUMED), in
# {MASCOT_ARC_SEGMENTS * 2} segments per quarter circle (geometry/mascot_rounded.obj, {triangles_rounded} triangles,
# volume {g(volume_rounded)} m^3). The mass properties are the sharp box's.
[shapes.rounded]
description = "geometry/mascot_rounded.obj: the box with edges rounded to {g(1e3 * MASCOT_EDGE_RADIUS)} mm (assumed)"

[[shapes.rounded.walls]]
name = "box"
type = "mesh"
file = "geometry/mascot_rounded.obj"

# The pre-impact attitudes of thesis Fig. 6.1 ([[bodies]] attitude = "NAME"): rotations of this
# frame for a motion along +x and the ground below (-z); a run turns them about z to the heading
# of the body's initial velocity.
{mascot_attitudes()}"""


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="\n") as f:
        f.write(text)


def main(root):
    vertices, triangles, volume = head_mesh()
    header = [
        "TAGSAM head (OSIRIS-REx), closed mesh: assets/bodies/tagsam_head.toml [shapes.mesh]",
        "written by tools/make_body_assets.py; metres; origin at the centre of the bottom face, z up",
        "the six surfaces of the thesis' Fig. 3.2, each %s m thick, revolved in %d segments"
        % (g(WALL_THICKNESS), MESH_SEGMENTS),
        "%d vertices, %d triangles, volume %s m^3"
        % (len(vertices), len(triangles), g(volume)),
    ]
    write(os.path.join(root, "geometry", "tagsam_head.obj"), obj_text(vertices, triangles, header))
    write(os.path.join(root, "assets", "bodies", "tagsam_head.toml"), head_preset())
    write(os.path.join(root, "assets", "bodies", "osiris_rex.toml"), spacecraft_preset())
    box_v, box_t, box_vol = rounded_box_mesh(MASCOT_SIZE, 0.0, 1)
    rnd_v, rnd_t, rnd_vol = rounded_box_mesh(MASCOT_SIZE, MASCOT_EDGE_RADIUS, MASCOT_ARC_SEGMENTS)
    size = " x ".join(g(x) for x in MASCOT_SIZE)
    for name, (v, t, vol), what in (
            ("mascot_box", (box_v, box_t, box_vol), "sharp edges"),
            ("mascot_rounded", (rnd_v, rnd_t, rnd_vol),
             "edges and corners rounded, radius %s m (ASSUMED)" % g(MASCOT_EDGE_RADIUS))):
        header = [
            "MASCOT lander (Hayabusa2), closed mesh: assets/bodies/mascot.toml",
            "written by tools/make_body_assets.py; metres; origin at the box's centre",
            "%s m box, %s" % (size, what),
            "%d vertices, %d triangles, volume %s m^3" % (len(v), len(t), g(vol)),
        ]
        write(os.path.join(root, "geometry", name + ".obj"), obj_text(v, t, header))
    write(os.path.join(root, "assets", "bodies", "mascot.toml"),
          mascot_preset(box_vol, rnd_vol, len(rnd_t)))


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(here))
