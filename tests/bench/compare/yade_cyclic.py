# YADE side of tests/bench/compare/compare.sh: the sgf-mc bench's constant-volume cyclic steps on
# the packing our bench exported (`sgf-mc bench dem --export-packing FILE`), one thread.
#
#   OMP_NUM_THREADS=1 yade -j1 -n -x yade_cyclic.py PACKING --dt DT [--steps S] [--warmup W]
#                                                  [--constant-rate] [--json-out FILE]
#
# Prints one line "SGF_YADE_RESULT {json}" (and writes the JSON to --json-out).
#
# The law is YADE's CohFrictMat / Ip2_CohFrictMat_CohFrictMat_CohFrictPhys /
# Law2_ScGeom6D_CohFrictPhys_CohesionMoment (incremental form, no cohesion) with NewtonIntegrator's
# local damping 0.2. YADE's k_n = 2·E_a·r_a·E_b·r_b/(E_a·r_a + E_b·r_b) is the series combination of
# k_i = 2·E_i·r_i, so giving every sphere its own material with E_i = k·σ0·r_i (about 2e8 Pa at
# r = 0.1 mm) reproduces our k_i = 2·k·σ0·r_i² *exactly*; poisson = 0.2 gives k_t = 0.2·k_n,
# alphaKr = 3 gives k_r = 3·k_t·r_a·r_b, etaRoll = 0.1 the cap 0.1·F_n·min(r), frictionAngle 15°.
# Twisting: alphaKtw = 0 (no twisting stiffness, as ours by default; YADE still evaluates the term).
# Differences that remain: YADE's shear increment and rotation of stored forces follow ScGeom
# (ours: core/README.md §2), YADE integrates the cell with H ← (I + L·Δt)·H (ours: exp(L·Δt)), and YADE
# keeps absolute velocities (the affine part is added when L changes, homoDeform = 2).
#
# Loading: by default a PyRunner (every step, placed before NewtonIntegrator) sets O.cell.velGrad to
# the sine of our bench: ε̇_zz = CSA·(sin ω(t+Δt) − sin ωt)/Δt, L = diag(ε̇/2, ε̇/2, −ε̇) (ε_zz
# compression positive), CSA = 0.2 %, f = 0.0083 Hz. --constant-rate fixes L at the sine's initial
# rate instead (no Python in the loop) to show what the PyRunner costs.
import argparse
import json
import math
import sys
import time

from yade import *  # noqa: F401,F403 (yade -x already provides these names; explicit for readers)
from yade import utils

ap = argparse.ArgumentParser()
ap.add_argument("packing")
ap.add_argument("--dt", type=float, required=True, help="time step [s]: time_step_s of our bench's JSON")
ap.add_argument("--steps", type=int, default=10000)
ap.add_argument("--warmup", type=int, default=200)
ap.add_argument("--density", type=float, default=1e13)
ap.add_argument("--k", type=float, default=2e7)
ap.add_argument("--sigma0", type=float, default=1e5)
ap.add_argument("--skin-factor", type=float, default=0.3, help="our Verlet skin / mean radius")
ap.add_argument("--csa", type=float, default=0.002)
ap.add_argument("--freq", type=float, default=0.0083)
ap.add_argument("--constant-rate", action="store_true")
ap.add_argument("--json-out", default="")
args = ap.parse_args(sys.argv[1:])


def read_packing(path):
    h, pos, rad = None, [], []
    for line in open(path):
        w = line.split()
        if not w or w[0].startswith("#"):
            continue
        if w[0] == "cell":
            h = [float(t) for t in w[1:10]]
        elif w[0] == "n":
            n = int(w[1])
        else:
            pos.append(Vector3(float(w[0]), float(w[1]), float(w[2])))
            rad.append(float(w[3]))
    assert h is not None and n == len(rad), "not an sgf-mc packing"
    return h, pos, rad


h, pos, rad = read_packing(args.packing)
n = len(rad)

O.periodic = True
O.cell.hSize = Matrix3(*h)  # rows as in the file; its columns are the cell vectors, as YADE's hSize
O.dt = args.dt

for x, r in zip(pos, rad):
    mat = CohFrictMat(young=args.k * args.sigma0 * r, poisson=0.2, frictionAngle=math.radians(15),
                      density=args.density, isCohesive=False, momentRotationLaw=True,
                      alphaKr=3.0, etaRoll=0.1, alphaKtw=0.0, etaTwist=-1.0)
    mid = O.materials.append(mat)
    O.bodies.append(utils.sphere(x, r, material=mid))

mean_r = sum(rad) / n
omega = 2 * math.pi * args.freq


def velgrad(t):
    dt = O.dt
    rate = args.csa * (math.sin(omega * (t + dt)) - math.sin(omega * t)) / dt  # ε̇_zz, compression +
    return Matrix3(0.5 * rate, 0, 0, 0, 0.5 * rate, 0, 0, 0, -rate)


def set_velgrad():
    O.cell.velGrad = velgrad(O.time)


# Our skin s is a pair distance (candidates closer than r_i + r_j + s, rebuild when 2·max|Δx| ≥ s);
# YADE's verletDist enlarges every body's bounds, so a pair is caught up to 2·verletDist: s/2.
engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=0.5 * args.skin_factor * mean_r),
    InteractionLoop(
        [Ig2_Sphere_Sphere_ScGeom6D(updateRotations=False)],  # the incremental law needs no total rotations
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)],
    ),
]
if not args.constant_rate:
    engines.append(PyRunner(command="set_velgrad()", iterPeriod=1))
engines.append(NewtonIntegrator(damping=0.2))
O.engines = engines
O.cell.velGrad = velgrad(0.0)

collider = engines[1]
O.run(args.warmup, True)
runs0 = collider.numAction
t0, c0 = time.perf_counter(), time.process_time()
O.run(args.steps, True)
wall, cpu = time.perf_counter() - t0, time.process_time() - c0

real = [i for i in O.interactions if i.isReal]
stress = utils.getStress()  # Love–Weber, tension positive
p = -(stress[0, 0] + stress[1, 1] + stress[2, 2]) / 3
# One contact's stiffness against ours, to show the law mapping is exact.
i0 = real[0]
r1, r2 = rad[i0.id1], rad[i0.id2]
k1, k2 = 2 * args.k * args.sigma0 * r1 ** 2, 2 * args.k * args.sigma0 * r2 ** 2
out = {
    "code": "yade",
    "version": version,
    "particles": n,
    "steps": args.steps,
    "warmup": args.warmup,
    "wall_s": wall,
    "cpu_s": cpu,  # process CPU time of the timed steps: cpu/wall is the share of the core it got
    "particle_steps_per_s": n * args.steps / wall,
    "contacts_per_particle": 2.0 * len(real) / n,
    "collider_runs": collider.numAction - runs0,
    "overlapping_per_particle": 2.0 * sum(1 for i in real if i.geom.penetrationDepth > 0) / n,
    "p_Pa": p,
    "time_step_s": O.dt,
    "loading": "constant rate" if args.constant_rate else "sine via PyRunner every step",
    "kn_check": i0.phys.kn / (k1 * k2 / (k1 + k2)),
    "kr_check": i0.phys.kr / (3 * 0.2 * (k1 * k2 / (k1 + k2)) * r1 * r2),
    "threads": O.numThreads if hasattr(O, "numThreads") else None,
}
line = json.dumps(out)
print("SGF_YADE_RESULT " + line)
if args.json_out:
    with open(args.json_out, "w") as f:
        f.write(line + "\n")
