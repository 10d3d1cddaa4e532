# The time-scaled variant of leap.yaml: 1000 particles and the loading frequency raised until the
# largest amplitude reaches the quasi-static limit I = 1e-3 (about 0.03 Hz instead of 0.0083 Hz,
# about 4x fewer steps per cycle). Runs in a few minutes on one core. Its error against the full
# case is stated in README.md ("Calibration curve").
schema: 1

campaign:
  name: leap-small
  seed: 1

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 1
  particles: 1000

contact:
  k_per_m: 2.0e7
  alpha_r: 3
  friction_deg: 15
  eta_r: 0.1
  shear_ratio: 0.2

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.2, 0.1, 0.05]
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3

numerics:
  density_kg_m3: 1.0e13
