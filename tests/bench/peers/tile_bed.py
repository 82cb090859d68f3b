#!/usr/bin/env python3
"""Builds the same-bed benchmark files: one settled bed tiled side by side, written once as a
LAMMPS data file (atom_style sphere: id type diameter density x y z) that regolith, LAMMPS and
LIGGGHTS all read, plus the regolith bench case (a scenario TOML) around it.

  python3 tile_bed.py SRC.data L NX NY OUT_STEM

SRC.data is a bed settled in an L x L box (walls at x = 0, L and y = 0, L, floor z = 0), e.g.
`regolith export-bed tests/bench/cases/default.toml SRC.data --checkpoint out/bench/bed_20000.h5`.
Tile (i, j) is the bed mirrored in x when i is odd and in y when j is odd, so that across a
seam each grain that touched the side wall faces its own mirror image: the packing is as dense
there as inside, and no two grains overlap by more than twice a grain's overlap with the wall
(up to ~2.2% of a radius at the floor of the 2e4 bed: the case allows 5%, max_initial_overlap).
Velocities are dropped (every code starts at rest, with no contact history).

Writes OUT_STEM.data (NX*NY*n grains; 2 atom types: 1 = grains, 2 = the peers' wall type,
unused by the grains) and OUT_STEM.toml (the law of tests/bench/cases/default.toml, walls at
x = 0, NX*L and y = 0, NY*L).
"""
import sys


def read_atoms(path):
    atoms, section = [], None
    with open(path) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if not s:
                continue
            if s[0].isalpha():
                section = s.split()[0]
                continue
            if section == "Atoms":
                _, _, d, rho, x, y, z = s.split()[:7]
                atoms.append((float(d), float(rho), float(x), float(y), float(z)))
    return atoms


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    src, side, nx, ny, stem = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    atoms = read_atoms(src)
    if not atoms:
        sys.exit(f"{src}: no Atoms section")
    ztop = max(z + d / 2 for d, _, _, _, z in atoms)
    n = len(atoms) * nx * ny
    lx, ly = nx * side, ny * side
    with open(stem + ".data", "w") as f:
        f.write(f"regolith same-bed benchmark: {src} tiled {nx} x {ny} (mirrored), units si\n\n")
        f.write(f"{n} atoms\n2 atom types\n\n")
        f.write(f"0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n0 {ztop + 0.03!r} zlo zhi\n\n")
        f.write("Atoms # sphere\n\n")
        k = 0
        for i in range(nx):
            for j in range(ny):
                for d, rho, x, y, z in atoms:
                    k += 1
                    xt = (i + 1) * side - x if i % 2 else i * side + x
                    yt = (j + 1) * side - y if j % 2 else j * side + y
                    f.write(f"{k} 1 {d!r} {rho!r} {xt!r} {yt!r} {z!r}\n")
    walls = [("floor", (0, 0, 0), (0, 0, 1)), ("x_lo", (0, 0, 0), (1, 0, 0)),
             ("x_hi", (lx, 0, 0), (-1, 0, 0)), ("y_lo", (0, 0, 0), (0, 1, 0)),
             ("y_hi", (0, ly, 0), (0, -1, 0))]
    with open(stem + ".toml", "w") as f:
        f.write(f"# Same-bed bench case written by tests/bench/peers/tile_bed.py: {n} grains of\n"
                f"# {stem}.data, the law of tests/bench/cases/default.toml.\n"
                "[simulation]\nname = \"bench_same_bed\"\nduration = 1.0\n"
                "gravity = [0.0, 0.0, -9.81]\nmax_initial_overlap = 0.05\n\n"
                "[materials.bench]\ndensity = 2500.0\nrestitution_normal = 0.5\n"
                "restitution_tangential = 0.5\nfriction_static = 0.5\nfriction_rolling = 0.1\n\n"
                "[contact]\nk_n = 2.0e4\nrolling = \"sds\"\n\n"
                "[timestep]\ndt = 1.5e-5\nskin = 1.0e-3\n\n")
        for name, p, nrm in walls:
            f.write(f"[[walls]]\nname = \"{name}\"\ntype = \"plane\"\n"
                    f"point = [{float(p[0])!r}, {float(p[1])!r}, {float(p[2])!r}]\n"
                    f"normal = [{float(nrm[0])}, {float(nrm[1])}, {float(nrm[2])}]\n"
                    "material = \"bench\"\n\n")
        f.write(f"[grains]\nfile = \"{stem.split('/')[-1]}.data\"\nfile_types = [\"bench\"]\n")
    print(f"wrote {stem}.data ({n} grains, box {lx} x {ly} m) and {stem}.toml")


if __name__ == "__main__":
    main()
