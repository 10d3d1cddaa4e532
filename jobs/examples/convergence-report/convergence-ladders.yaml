# The full-size error study, as run: the reference test (Ottawa F65, 100 kPa, e0 0.608, the
# calibrated law ottawa_f65_leap, 3000 particles) at CSA 0.1, 0.2 and 0.4 %, each CSA time-scaled on its
# own, over three ladders around I = 1e-3, c = 0.5, 3000 particles, every rung on the same 8 samples:
#   inertial number 2.5e-4 (the reference: the paper's 0.0083 Hz is I = 1e-4 to 4e-4 here), 1e-3, 2e-3;
#   time-step factor 0.25 (reference), 0.5, 0.8;
#   particle count 1000, 3000, 8000 (reference).
#   mpirun -n 2 sgf-mc jobs/examples/convergence-report/convergence-ladders.yaml
# Cost: 7 distinct settings x 8 samples = 56 tasks, 168 tests; about 11 base samples per seed (a base
# sample is ~2 min on one core), about 3 core-hours.
schema: 1

campaign:
  name: convergence-ladders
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

checkpoint:
  interval_s: 300

convergence:
  seeds: 8
  settings:
    - {name: target_inertial_number, values: [2.5e-4, 1.0e-3, 2.0e-3]}
    - {name: time_step_factor, values: [0.25, 0.5, 0.8]}
    - {name: particles, values: [1000, 3000, 8000]}
