#!/usr/bin/env python3
"""Convert an sgf-mc packing (`sgf-mc bench dem --export-packing FILE`) into a LAMMPS data file
(atom_style sphere) plus an include file with the contact law of core/README.md §2 mapped onto
`pair_style granular` (hooke + linear_history + rolling sds), for tests/bench/compare/lammps_cyclic.in.

The packing text format (io/PackingText.h), SI units:
    # sgf-mc packing 1
    cell Hxx Hxy Hxz Hyx Hyy Hyz Hzx Hzy Hzz      (H row by row; its columns are the cell vectors)
    n N
    x y z r                                        (N lines)

Our law has a per-particle spring k_i = 2·k·σ0·r_i², combined in series, so k_n differs for every
pair. LAMMPS' granular coefficients are per pair of atom *types*, so the radii are binned into
--types log-spaced classes (default 16: inside a class r varies by 3^(1/16) ≈ 7 %, k_i by ±7 %) and
every class pair I ≤ J gets its own pair_coeff line, with k_I taken from the class's mean r².
Mapping (R = r_I·r_J/(r_I + r_J), LAMMPS' R_eff):
    hooke k_n = k_I·k_J/(k_I + k_J)                       [N/m]
    linear_history k_t = υ·k_n, μ_s = tan μ                (υ = 0.2, μ = 15°)
    rolling sds: LAMMPS' rolling "displacement" is R·θ and its torque R·(n × F_r), so a rolling
        stiffness k_r = α_r·k_t·r_I·r_J [N·m/rad] is k_roll = k_r / R²  [N/m], and the cap
        |M_r| ≤ η_r·F_n·min(r) is μ_roll = η_r·min(r_I, r_J)/R.
    damping: LAMMPS has no local (Cundall) damping; `damping mass_velocity` (η_n = η_n0·m_eff) with
        a damping ratio ξ = λ/π (λ = 0.2 our local damping: both dissipate the same energy per cycle
        of a linear oscillator) on the normal, tangential and rolling modes.
Pure Python (no numpy), so any python3 runs it.
"""
import argparse
import math
import sys


def read_packing(path):
    h, n, pos, rad = None, None, [], []
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            w = s.split()
            if w[0] == "cell":
                v = [float(t) for t in w[1:10]]
                h = [v[0:3], v[3:6], v[6:9]]
            elif w[0] == "n":
                n = int(w[1])
            else:
                if len(w) != 4:
                    sys.exit(f"{path}:{lineno}: expected 'x y z r'")
                x, y, z, r = (float(t) for t in w)
                pos.append((x, y, z))
                rad.append(r)
    if h is None or n is None or n != len(rad):
        sys.exit(f"{path}: not an sgf-mc packing (cell, n and {n} particle lines expected, got {len(rad)})")
    return h, pos, rad


def inverse3(m):
    (a, b, c), (d, e, f), (g, hh, i) = m
    det = a * (e * i - f * hh) - b * (d * i - f * g) + c * (d * hh - e * g)
    if det <= 0:
        sys.exit("cell matrix must have a positive determinant")
    return [[(e * i - f * hh) / det, (c * hh - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * hh - e * g) / det, (b * g - a * hh) / det, (a * e - b * d) / det]], det


def mat_vec(m, v):
    return [m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]]


def lammps_box(h):
    """LAMMPS wants the cell vectors as a = (lx,0,0), b = (xy,ly,0), c = (xz,yz,lz): an upper
    triangular H with the same lengths and angles (a rotation of ours; positions follow through
    reduced coordinates)."""
    a = [h[0][0], h[1][0], h[2][0]]
    b = [h[0][1], h[1][1], h[2][1]]
    c = [h[0][2], h[1][2], h[2][2]]
    dot = lambda u, v: u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    lx = math.sqrt(dot(a, a))
    xy = dot(b, a) / lx
    ly = math.sqrt(dot(b, b) - xy * xy)
    xz = dot(c, a) / lx
    yz = (dot(b, c) - xy * xz) / ly
    lz = math.sqrt(dot(c, c) - xz * xz - yz * yz)
    return [[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("packing")
    ap.add_argument("--data", required=True, help="LAMMPS data file to write")
    ap.add_argument("--coeffs", required=True, help="LAMMPS include file to write (pair_coeff lines, variables)")
    ap.add_argument("--types", type=int, default=16, help="radius classes (atom types)")
    ap.add_argument("--density", type=float, default=1e13, help="ρ [kg/m³] (sgf-mc bench: 1e13)")
    ap.add_argument("--k", type=float, default=2e7, help="k [1/m] of k_i = 2·k·σ0·r_i²")
    ap.add_argument("--sigma0", type=float, default=1e5, help="σ0 [Pa] of k_i")
    ap.add_argument("--shear-ratio", type=float, default=0.2, help="υ = k_t/k_n")
    ap.add_argument("--friction-deg", type=float, default=15.0)
    ap.add_argument("--alpha-r", type=float, default=3.0)
    ap.add_argument("--eta-r", type=float, default=0.1)
    ap.add_argument("--local-damping", type=float, default=0.2, help="our λ; ξ = λ/π")
    ap.add_argument("--skin-factor", type=float, default=0.3, help="neighbour skin / mean radius (ours: 0.3)")
    ap.add_argument("--dt", type=float, default=0.0, help="time step [s]; 0: 0.5·min r·sqrt(2rρ/k_i), ours")
    ap.add_argument("--csa", type=float, default=0.002, help="cyclic strain amplitude")
    ap.add_argument("--freq", type=float, default=0.0083, help="loading frequency [Hz]")
    a = ap.parse_args()

    h, pos, rad = read_packing(a.packing)
    n = len(rad)
    hinv, volume = inverse3(h)
    box = lammps_box(h)
    rmin, rmax = min(rad), max(rad)
    nt = max(1, a.types)
    span = math.log(rmax / rmin) if rmax > rmin else 1.0

    def rclass(r):
        return min(nt - 1, int(nt * math.log(r / rmin) / span)) if rmax > rmin else 0

    types = [rclass(r) for r in rad]
    sum_r2 = [0.0] * nt
    count = [0] * nt
    for t, r in zip(types, rad):
        sum_r2[t] += r * r
        count[t] += 1
    # Empty classes still need coefficients; give them the class's geometric-centre radius.
    rep = []
    for t in range(nt):
        if count[t]:
            rep.append(math.sqrt(sum_r2[t] / count[t]))
        else:
            rep.append(rmin * math.exp(span * (t + 0.5) / nt))

    stiff = lambda r: 2.0 * a.k * a.sigma0 * r * r
    mass = lambda r: a.density * 4.0 / 3.0 * math.pi * r ** 3
    xi = a.local_damping / math.pi
    dt = a.dt if a.dt > 0 else 0.5 * min(r * math.sqrt(2 * r * a.density / stiff(r)) for r in rad)
    mean_r = sum(rad) / n
    skin = a.skin_factor * mean_r

    with open(a.data, "w") as f:
        f.write(f"LAMMPS data file from sgf-mc packing {a.packing} ({n} spheres, {nt} radius classes)\n\n")
        f.write(f"{n} atoms\n{nt} atom types\n\n")
        lx, xy, xz = box[0]
        ly, yz = box[1][1], box[1][2]
        lz = box[2][2]
        f.write(f"0 {lx!r} xlo xhi\n0 {ly!r} ylo yhi\n0 {lz!r} zlo zhi\n")
        if abs(xy) + abs(xz) + abs(yz) > 1e-12 * (lx + ly + lz):
            f.write(f"{xy!r} {xz!r} {yz!r} xy xz yz\n")
        f.write("\nAtoms # sphere\n\n")
        for i, (x, r) in enumerate(zip(pos, rad)):
            s = [v - math.floor(v) for v in mat_vec(hinv, x)]  # wrapped reduced coordinates
            xl = mat_vec(box, s)
            f.write(f"{i + 1} {types[i] + 1} {2 * r!r} {a.density!r} {xl[0]!r} {xl[1]!r} {xl[2]!r}\n")

    tan_mu = math.tan(math.radians(a.friction_deg))
    with open(a.coeffs, "w") as f:
        f.write(f"# generated by packing_to_lammps.py from {a.packing}: the core/README.md §2 law on {nt} radius classes\n")
        f.write(f"variable dt equal {dt!r}\n")
        f.write(f"variable skin equal {skin!r}\n")
        f.write(f"variable csa equal {a.csa!r}\n")
        f.write(f"variable period equal {1.0 / a.freq!r}\n")
        f.write(f"variable lz0 equal {box[2][2]!r}\n")
        f.write(f"variable natoms equal {n}\n")
        f.write("pair_style granular\n")
        for i in range(nt):
            for j in range(i, nt):
                ri, rj = rep[i], rep[j]
                ki, kj = stiff(ri), stiff(rj)
                kn = ki * kj / (ki + kj)
                kt = a.shear_ratio * kn
                reff = ri * rj / (ri + rj)
                meff = mass(ri) * mass(rj) / (mass(ri) + mass(rj))
                ieff_i, ieff_j = 0.4 * mass(ri) * ri * ri, 0.4 * mass(rj) * rj * rj
                ieff = ieff_i * ieff_j / (ieff_i + ieff_j)
                kroll = a.alpha_r * kt * ri * rj / (reff * reff)
                muroll = a.eta_r * min(ri, rj) / reff
                eta_n0 = 2 * xi * math.sqrt(kn / meff)            # mass_velocity: η_n = η_n0·m_eff [1/s]
                x_gt = math.sqrt(a.shear_ratio)                   # η_t = x_γt·η_n: the same ξ for k_t
                groll = 2 * xi * math.sqrt(kroll * ieff) / reff   # ξ on the rolling mode [N·s/m]
                f.write(f"pair_coeff {i + 1} {j + 1} hooke {kn:.9g} {eta_n0:.9g} "
                        f"tangential linear_history {kt:.9g} {x_gt:.9g} {tan_mu:.9g} "
                        f"rolling sds {kroll:.9g} {groll:.9g} {muroll:.9g} damping mass_velocity\n")
    print(f"packing_to_lammps: {n} spheres, r {rmin:.4g}–{rmax:.4g} m, {nt} classes, dt {dt:.6g} s, "
          f"skin {skin:.4g} m, cell volume {volume:.6g} m³", file=sys.stderr)


if __name__ == "__main__":
    main()
