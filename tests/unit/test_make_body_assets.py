#!/usr/bin/python3
"""tools/make_body_assets.py: its surface integrals against closed forms, and the files it
writes against the ones in the repository (the presets hold what the script computes).

Usage: test_make_body_assets.py SOURCE_DIR SCRATCH_DIR
"""
import importlib.util
import math
import os
import sys

source, scratch = sys.argv[1], sys.argv[2]
spec = importlib.util.spec_from_file_location(
    "make_body_assets", os.path.join(source, "tools", "make_body_assets.py"))
tool = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tool)

failures = []


def close(name, got, want, rel=1e-9):
    if abs(got - want) > rel * abs(want):
        failures.append("%s: %r, closed form %r (relative %.3g)" % (name, got, want,
                                                                    abs(got - want) / abs(want)))


# A thin cylindrical shell of radius a, from z = 0 to H, mass m: I_zz = m a^2,
# I_xx about its centre = m (a^2 / 2 + H^2 / 12), centre of mass at H / 2.
a, H, m = 0.15, 0.1, 20.0
zc, ixx, izz, sigma = tool.shell_mass_properties([((a, 0.0), (a, H))], m)
close("thin cylinder z_c", zc, H / 2)
close("thin cylinder I_xx", ixx, m * (a * a / 2 + H * H / 12))
close("thin cylinder I_zz", izz, m * a * a)
close("thin cylinder sigma", sigma, m / (2 * math.pi * a * H))
# A flat annulus, radii r0 < r1 at height z: I_zz = m (r0^2 + r1^2) / 2, I_xx = I_zz / 2.
r0, r1, z = 0.075, 0.15, 0.3
zc, ixx, izz, _ = tool.shell_mass_properties([((r0, z), (r1, z))], m)
close("annulus z_c", zc, z)
close("annulus I_zz", izz, m * (r0 * r0 + r1 * r1) / 2)
close("annulus I_xx", ixx, m * (r0 * r0 + r1 * r1) / 4)
# A cone's lateral surface, apex at the origin, base radius r at height h: I_zz = m r^2 / 2,
# centre of mass at 2h/3, I_xx about the apex = m (r^2 / 4 + h^2 / 2).
r, h = 0.2, 0.3
zc, ixx, izz, _ = tool.shell_mass_properties([((0.0, 0.0), (r, h))], m)
close("cone z_c", zc, 2 * h / 3)
close("cone I_zz", izz, m * r * r / 2)
close("cone I_xx", ixx, m * (r * r / 4 + h * h / 2) - m * zc * zc)
# The box-and-panels spacecraft: a box alone (no panel mass) gives the box's moments.
saved = tool.ARRAY_MASS
tool.ARRAY_MASS = 0.0
ixx, iyy, izz = tool.box_and_panels_inertia()
tool.ARRAY_MASS = saved
close("box I_xx", ixx, tool.SPACECRAFT_MASS * (2.4 ** 2 + 3.2 ** 2) / 12)
close("box I_zz", izz, tool.SPACECRAFT_MASS * (2.4 ** 2 + 2.4 ** 2) / 12)

# MASCOT's boxes: closed (every edge in two triangles, once each way: outward, consistently
# wound), the sharp box's volume exact, the rounded one's against the closed form of a box
# swept by a sphere, V = a b c + 2 r (a b + b c + c a) + pi r^2 (a + b + c) + 4/3 pi r^3 (a, b, c
# the inner box), to 2e-4: the arcs' chords cut (1 - sin t / t) = 6e-3 of the edge cylinders'
# volume at t = pi/16, which is 1.3% of the whole.
def closed(triangles):
    edges = {}
    for t in triangles:
        for k in range(3):
            e = (t[k], t[(k + 1) % 3])
            edges[e] = edges.get(e, 0) + 1
    return all(n == 1 and edges.get((b, a), 0) == 1 for (a, b), n in edges.items())


size = tool.MASCOT_SIZE
v, t, vol = tool.rounded_box_mesh(size, 0.0, 1)
close("MASCOT box volume", vol, size[0] * size[1] * size[2], rel=1e-12)
if len(t) != 12 or not closed(t):
    failures.append("MASCOT box: %d triangles, closed %s" % (len(t), closed(t)))
r = tool.MASCOT_EDGE_RADIUS
v, t, vol = tool.rounded_box_mesh(size, r, tool.MASCOT_ARC_SEGMENTS)
a, b, c = (x - 2 * r for x in size)
close("MASCOT rounded box volume", vol,
      a * b * c + 2 * r * (a * b + b * c + c * a) + math.pi * r * r * (a + b + c)
      + 4.0 / 3.0 * math.pi * r ** 3, rel=2e-4)
if not closed(t):
    failures.append("MASCOT rounded box: not closed")
far = max(max(abs(p[k]) - 0.5 * size[k] for k in range(3)) for p in v)
if far > 1e-12:
    failures.append("MASCOT rounded box reaches %g m beyond the box" % far)

# The files in the repository are what the script writes now (deterministic, byte for byte).
tool.main(scratch)
for rel in ("geometry/tagsam_head.obj", "assets/bodies/tagsam_head.toml",
            "assets/bodies/osiris_rex.toml", "assets/bodies/mascot.toml", "geometry/mascot_box.obj",
            "geometry/mascot_rounded.obj"):
    with open(os.path.join(source, rel), "rb") as f:
        committed = f.read()
    with open(os.path.join(scratch, rel), "rb") as f:
        written = f.read()
    if committed != written:
        failures.append("%s differs from what tools/make_body_assets.py writes: run it again" % rel)

for f in failures:
    print("FAIL:", f)
print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
