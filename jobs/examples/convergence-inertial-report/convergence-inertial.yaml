# The inertial-number ladder of the full-size error study (convergence-report/), a stated part of it: 4 common
# seeds (of the 8 asked), CSA 0.1, 0.2 and 0.4 %, the calibrated law ottawa_f65_leap, 3000 particles,
# 100 kPa, e0 0.608, each CSA time-scaled on its own to I = 2.5e-4 (about the paper's 0.0083 Hz at
# 0.2 %), 1e-3, 2e-3 and 5e-3. The other ladders (time step, particle count, skin) are in convergence.yaml.
schema: 1

campaign:
  name: convergence-inertial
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
  seeds: 4
  settings:
    - {name: target_inertial_number, values: [2.5e-4, 1.0e-3, 2.0e-3, 5.0e-3]}
