# leap.yaml on one 1000-particle sample: the calibrated law ottawa_f65_leap and the same time scaling
# (each CSA at I = 1e-3 on its own). About a minute on one core; for trying settings, not for numbers:
# one sample of 1000 particles scatters by about 30 % around the 3000-particle means of leap.yaml
# (jobs/examples/calibration-report/).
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
  file: ottawa_f65_leap

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.2, 0.1, 0.05]
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3
  scale_each_csa: true

numerics:
  density_kg_m3: 1.0e13
