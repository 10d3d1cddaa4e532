# The particle-count ladder of the full-size error study, at the defaults the time-step and
# inertial-number ladders chose (c 0.7 in the test, 0.5 in the consolidation; each CSA time-scaled on
# its own to I = 1e-3). The reference test otherwise as in ../convergence-test-c-report/: Ottawa F65,
# 100 kPa, e0 0.608, the calibrated law ottawa_f65_leap, CSA 0.1, 0.2 and 0.4 %, campaign seed 3.
# The rungs cannot pair: a packing of 1000 spheres is not a packing of 8000, so each rung is its own
# Monte Carlo sample of 8 realizations and the bias carries both rungs' standard errors.
#   mpirun -n 2 sgf-mc jobs/examples/convergence-particles-report/convergence-particles.yaml
# Cost: 3 rungs x 8 samples = 24 tasks, 72 tests; `sgf-mc check` prints the estimate.
schema: 1

campaign:
  name: convergence-particles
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
    - {name: particles, values: [1000, 3000, 8000]}
