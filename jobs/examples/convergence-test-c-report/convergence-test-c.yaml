# The time-step ladder of the full-size error study, redesigned so that it pairs: c varies in the
# cyclic test only (test.time_step_factor), and every rung tests the same packings, consolidated at
# numerics.time_step_factor 0.5. The reference test otherwise as in ../convergence-report/: Ottawa F65,
# 100 kPa, e0 0.608, the calibrated law ottawa_f65_leap, 3000 particles, CSA 0.1, 0.2 and 0.4 %, each
# CSA time-scaled on its own to I = 1e-3 (the defaults), campaign seed 3 (the samples of that study).
#   mpirun -n 2 sgf-mc jobs/examples/convergence-test-c-report/convergence-test-c.yaml
# Cost: 3 rungs x 8 samples = 24 tasks, 72 tests; about 0.9 core-hours (the c = 0.25 rung is half of it).
schema: 1

campaign:
  name: convergence-test-c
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
  csa_percent: [0.1, 0.2, 0.4]
  max_cycles: 100
  time_scaling: frequency
  target_inertial_number: 1.0e-3
  scale_each_csa: true

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2
  time_step_factor: 0.5

checkpoint:
  interval_s: 300

convergence:
  seeds: 8
  settings:
    - {name: test_time_step_factor, values: [0.25, 0.5, 0.8]}
