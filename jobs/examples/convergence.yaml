# Error against run time (analysis/README.md §9): the reference test of the study (Ottawa F65, 100 kPa, e0 = 0.608,
# CSA 0.2 %, the calibrated law ottawa_f65_leap) over ladders of the settings that trade accuracy for time
# (time-step factor, inertial number of the time scaling, particle count, Verlet skin), one at a time
# around c = 0.5, I = 1e-3, 3000 particles, skin 0.3, each on the same 8 samples.
#   mpirun -n 64 sgf-mc jobs/examples/convergence.yaml && sgf-mc analyze convergence.h5
# Cost: 13 distinct settings x 8 seeds. One base test (3000 particles, I = 1e-3, 3,526 steps per
# cycle) is ~35 s per 20 cycles on one core; the rungs cost 4x (c = 0.125, I = 2.5e-4), 2x (c = 0.25,
# I = 5e-4, 6000 particles) down to 1/6 (500 particles), 18.8 base tests per seed in all: about 1.5
# core-hours at 20 cycles per test, 4 at 50. jobs/examples/convergence-small.yaml: the same in minutes.
schema: 1

campaign:
  name: convergence
  type: convergence
  seed: 3

material:
  file: ottawa_f65

sample:
  cov: [0]
  particles: 3000

contact: {file: ottawa_f65_leap}

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.2]
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2

convergence:
  seeds: 8
  settings:
    - {name: time_step_factor, values: [0.125, 0.25, 0.5, 0.8]}
    - {name: target_inertial_number, values: [2.5e-4, 5.0e-4, 1.0e-3, 2.0e-3, 5.0e-3]}
    - {name: particles, values: [500, 1000, 3000, 6000]}
    - {name: skin_factor, values: [0.1, 0.3, 0.6]}
