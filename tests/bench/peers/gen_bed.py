#!/usr/bin/env python3
"""Write the common initial (unsettled) grain configuration as a LAMMPS/LIGGGHTS data file.

Grains sit on a simple cubic lattice of spacing 11.2 mm (> 11 mm, the largest diameter) with
+-0.09 mm jitter, so no two grains overlap; radii are uniform in [4.5, 5.5] mm, density
2500 kg/m^3. Columns (atom_style sphere / granular): id type diameter density x y z.
Two atom types are declared: type 1 = grains, type 2 = unused by the grains (LIGGGHTS uses
it as the wall material). Usage: gen_bed.py N L out.data [seed]
"""
import random
import sys

n = int(sys.argv[1])
box = float(sys.argv[2])
out = sys.argv[3]
seed = int(sys.argv[4]) if len(sys.argv) > 4 else 12345
rng = random.Random(seed)

rmin, rmax, rho = 4.5e-3, 5.5e-3, 2500.0
a = 11.2e-3                 # lattice spacing, m
jit = 0.09e-3               # jitter amplitude, m: 2*rmax + 2*jit < a
margin = rmax + jit + 0.1e-3
per_row = int((box - 2 * margin) / a) + 1
x0 = 0.5 * (box - (per_row - 1) * a)
per_layer = per_row * per_row
layers = (n + per_layer - 1) // per_layer
zmax = margin + layers * a + 0.05

lines = []
i = 0
for k in range(layers):
    for jy in range(per_row):
        for ix in range(per_row):
            if i >= n:
                break
            i += 1
            r = rng.uniform(rmin, rmax)
            x = x0 + ix * a + rng.uniform(-jit, jit)
            y = x0 + jy * a + rng.uniform(-jit, jit)
            z = margin + k * a + rng.uniform(-jit, jit)
            lines.append(f"{i} 1 {2*r:.9e} {rho:.1f} {x:.9e} {y:.9e} {z:.9e}")

with open(out, "w") as f:
    f.write(f"regolith peer benchmark bed: N={n} box={box} lattice={per_row}x{per_row}x{layers}\n\n")
    f.write(f"{n} atoms\n2 atom types\n\n")
    f.write(f"0.0 {box} xlo xhi\n0.0 {box} ylo yhi\n0.0 {zmax:.6f} zlo zhi\n\n")
    f.write("Atoms\n\n")
    f.write("\n".join(lines) + "\n")
print(f"{out}: N={n} box={box} lattice {per_row}x{per_row}x{layers} top z={zmax:.3f}")
