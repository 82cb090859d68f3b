#!/usr/bin/python3
"""Bulk elastic moduli of a granular sample from an oedometric compression run.

Usage: /usr/bin/python3 tools/compression.py RUN.h5 [--window LO HI] [--sound-speed C]
                                             [--plot OUT.png] [--json OUT.json]

RUN.h5 is a run of scenarios/calibration/compression.toml: grains between a floor, two smooth
walls at x = lo and hi and a smooth piston plane moving down at constant velocity, periodic in
y, so that the sample cannot strain sideways (thesis Sec. 3.4.1, Fig. 3.3-3.4). From the walls'
forces (N, /timeseries/wall_force/NAME):

  sigma_zz  = piston force / A                      (Pa; A = box length in x times in y)
  sigma_xx  = mean of the x walls' forces / (L_y h)  (Pa; h the piston's height above the floor)
  eps_zz    = (h0 - h) / h0                          (h0: the height at the window's start)

Over the window where sigma_zz d / k_n lies in [LO, HI] (default 5e-4 to 1.5e-3: mean overlaps of
~0.1% of a radius, past the loose top layer the piston first packs; d the mean grain diameter),
straight-line fits give

  M  = d sigma_zz / d eps_zz   the constrained (P-wave) modulus, the thesis' "Young's modulus":
                               pressure on the forcing wall over the strain (Pa)
  K0 = d sigma_xx / d sigma_zz the lateral stress ratio, the thesis' "Poisson ratio" measure:
                               tangential over normal pressure

and, for an isotropic elastic solid with that M and K0 (zero lateral strain: sigma_xx =
nu / (1 - nu) sigma_zz; M = E (1 - nu) / ((1 + nu)(1 - 2 nu)); e.g. Jaeger, Cook and Zimmerman,
Fundamentals of Rock Mechanics, 4th ed., Sec. 5.3):

  nu = K0 / (1 + K0),  E = M (1 + nu)(1 - 2 nu) / (1 - nu)

the packing fraction phi and bulk density at h0, the P-wave speed c_p = sqrt(M / rho_bulk), the
mean coordination number Z = 2 contacts / N over the window, and the uniform-strain (Voigt)
estimate of M for linear springs (derived in compression_voigt below), an upper bound on the
measured M. Linear contact springs make every stress proportional to k_n at a given strain, so
the k_n that gives a sound speed C is k_n (C / c_p)^2 (--sound-speed, m/s; thesis Sec. 3.4.1
chooses k_n this way).
"""
import argparse
import json
import math
import sys
import tomllib

import h5py
import numpy as np


def compression_voigt(phi, z, k_n, k_t, radius):
    """Uniform-strain (Voigt) constrained modulus of a random isotropic packing (Pa).

    Every contact of two grains of radius R follows the mean strain e: its branch vector 2R n
    stretches by 2R e.n, the normal spring carries k_n 2R (n.e.n) and the tangential one k_t times
    the rest. With N_c / V = phi Z / (2 (4/3) pi R^3) contacts per volume, stress = (1/V) sum of
    force x branch vector, and the isotropic averages <n_i n_j> = delta_ij / 3 and
    <n_i n_j n_k n_l> = (d_ij d_kl + d_ik d_jl + d_il d_jk) / 15, this gives the Lame constants
    lambda = a (k_n - k_t) / 15 and mu = a (2 k_n + 3 k_t) / 30 with a = 3 phi Z / (2 pi R): bulk
    modulus K = phi Z k_n / (6 pi R), shear modulus mu = phi Z (2 k_n + 3 k_t) / (20 pi R) (the
    linear-spring form of Digby 1981, J. Appl. Mech. 48, 803 and Walton 1987, J. Mech. Phys.
    Solids 35, 213). The affine displacement field is admissible but not relaxed, so by the
    principle of minimum potential energy the true incremental moduli lie below it.
    """
    bulk = phi * z * k_n / (6 * math.pi * radius)
    shear = phi * z * (2 * k_n + 3 * k_t) / (20 * math.pi * radius)
    return bulk + 4 * shear / 3


def analyse(path, window=(5e-4, 1.5e-3), sound_speed=0.0):
    with h5py.File(path, "r") as f:
        raw = f["scenario"][()]
        sc = tomllib.loads(raw.decode() if isinstance(raw, bytes) else raw)
        ts = f["timeseries"]
        t = ts["time"][:]
        force = {w: ts["wall_force/" + w][:] for w in ("piston", "floor", "x_lo", "x_hi")}
        contacts = ts["contacts"][:]
        r = f["grains/radius"][:]
    walls = {w["name"]: w for w in sc["walls"]}
    for name in ("piston", "floor", "x_lo", "x_hi"):
        if name not in walls:
            sys.exit(f"compression.py: {path}: no wall '{name}' (a run of "
                     "scenarios/calibration/compression.toml?)")
    box_y = sc.get("periodic", {}).get("y")
    if not box_y:
        sys.exit(f"compression.py: {path}: the run is not periodic in y")
    length_x = walls["x_hi"]["point"][0] - walls["x_lo"]["point"][0]
    length_y = box_y[1] - box_y[0]
    area = length_x * length_y
    piston = walls["piston"]
    v = piston["motion"]["velocity"][2]
    h = piston["point"][2] + v * t - walls["floor"]["point"][2]  # m, piston above the floor
    k_n = float(sc["contact"]["k_n"])
    k_t = k_n * float(sc["contact"].get("k_t_over_k_n", 2 / 7))
    mats = sc["materials"]
    grain_material = next((m for m in mats if m != "smooth"), None)
    rho = float(mats[grain_material]["density"])
    d = 2 * float(np.mean(r))
    s_zz = force["piston"][:, 2] / area
    s_floor = -force["floor"][:, 2] / area
    s_xx = 0.5 * (force["x_hi"][:, 0] - force["x_lo"][:, 0]) / (length_y * h)
    load = s_zz * d / k_n
    # the window: from the first row above LO to the first row above HI after it
    above_lo = np.nonzero(load >= window[0])[0]
    if len(above_lo) == 0:
        sys.exit(f"compression.py: {path}: sigma_zz d / k_n never reaches {window[0]:g} "
                 f"(largest {load.max():.3g}): run longer")
    i0 = above_lo[0]
    above_hi = np.nonzero(load[i0:] >= window[1])[0]
    if len(above_hi) == 0:
        sys.exit(f"compression.py: {path}: sigma_zz d / k_n never reaches {window[1]:g} "
                 f"(largest {load.max():.3g}): run longer")
    i1 = i0 + above_hi[0]
    if i1 - i0 < 5:
        sys.exit(f"compression.py: {path}: only {i1 - i0} rows in the window: "
                 "a smaller output.timeseries_interval")
    sel = slice(i0, i1 + 1)
    h0 = h[i0]
    eps = (h0 - h) / h0
    m_fit = np.polyfit(eps[sel], s_zz[sel], 1)[0]
    k0 = np.polyfit(s_zz[sel], s_xx[sel], 1)[0]
    nu = k0 / (1 + k0)
    young = m_fit * (1 + nu) * (1 - 2 * nu) / (1 - nu)
    phi = float(np.sum(4 / 3 * math.pi * r ** 3)) / (area * h0)
    rho_bulk = phi * rho
    c_p = math.sqrt(m_fit / rho_bulk)
    z = float(np.mean(2 * contacts[sel] / len(r)))
    m_voigt = compression_voigt(phi, z, k_n, k_t, d / 2)
    weight = float(np.sum(rho * 4 / 3 * math.pi * r ** 3)) * abs(sc["simulation"]["gravity"][2])
    res = {
        "run": str(path),
        "k_n": k_n, "k_t": k_t, "grain_diameter": d,
        "window_stress_pa": [float(s_zz[i0]), float(s_zz[i1])],
        "window_strain": [0.0, float(eps[i1])],
        "strain_at_window_start": float((h[0] - h0) / h[0]),
        "constrained_modulus_pa": float(m_fit),
        "lateral_ratio_k0": float(k0),
        "poisson_ratio": float(nu),
        "youngs_modulus_pa": float(young),
        "packing_fraction": phi,
        "bulk_density_kg_m3": rho_bulk,
        "p_wave_speed_m_s": c_p,
        "coordination_number": z,
        "voigt_constrained_modulus_pa": m_voigt,
        # force balance over the window: the floor carries the piston's load plus the weight
        "floor_over_piston": float(np.mean((s_floor[sel] - weight / area) / s_zz[sel])),
        "x_walls_ratio": float(np.mean(force["x_hi"][sel, 0] / -force["x_lo"][sel, 0])),
    }
    if sound_speed > 0:
        res["sound_speed_target_m_s"] = sound_speed
        res["k_n_for_target_n_m"] = k_n * (sound_speed / c_p) ** 2
    return res, (eps, s_zz, s_xx, sel)


def plot(res, curves, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    eps, s_zz, s_xx, sel = curves
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(eps * 100, s_zz / 1e3, color="tab:green", label=r"piston, $\sigma_{zz}$")
    ax.plot(eps * 100, s_xx / 1e3, color="tab:blue", label=r"x walls, $\sigma_{xx}$")
    ax.axvspan(eps[sel][0] * 100, eps[sel][-1] * 100, color="0.9", label="fit window")
    ax.set_xlim(min(-0.5, eps[sel][0] * 100 - 0.5), eps[sel][-1] * 100 * 2.5)
    ax.set_ylim(0, max(s_zz[sel].max() * 2.5 / 1e3, 1))
    ax.set_xlabel("strain, from the window's start (%)")
    ax.set_ylabel("stress (kPa)")
    ax.set_title(f"M = {res['constrained_modulus_pa'] / 1e6:.2f} MPa, K0 = "
                 f"{res['lateral_ratio_k0']:.2f}, nu = {res['poisson_ratio']:.2f}, "
                 f"E = {res['youngs_modulus_pa'] / 1e6:.2f} MPa", fontsize=9)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--window", nargs=2, type=float, default=[5e-4, 1.5e-3],
                    metavar=("LO", "HI"), help="sigma_zz d / k_n range of the fits")
    ap.add_argument("--sound-speed", type=float, default=0.0,
                    help="m/s: print the k_n that gives this P-wave speed")
    ap.add_argument("--plot", help="PNG of the stresses against the strain")
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args()
    res, curves = analyse(a.run, tuple(a.window), a.sound_speed)
    line = (f"{a.run}: M {res['constrained_modulus_pa'] / 1e6:.3f} MPa, K0 "
            f"{res['lateral_ratio_k0']:.3f}, nu {res['poisson_ratio']:.3f}, E "
            f"{res['youngs_modulus_pa'] / 1e6:.3f} MPa, phi {res['packing_fraction']:.3f}, "
            f"c_p {res['p_wave_speed_m_s']:.1f} m/s, Z {res['coordination_number']:.2f}, "
            f"Voigt M {res['voigt_constrained_modulus_pa'] / 1e6:.2f} MPa "
            f"(window {res['window_stress_pa'][0] / 1e3:.1f}-"
            f"{res['window_stress_pa'][1] / 1e3:.1f} kPa, k_n {res['k_n']:g} N/m)")
    if a.sound_speed > 0:
        line += f"; k_n for c_p = {a.sound_speed:g} m/s: {res['k_n_for_target_n_m']:.3g} N/m"
    print(line)
    if a.plot:
        plot(res, curves, a.plot)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
