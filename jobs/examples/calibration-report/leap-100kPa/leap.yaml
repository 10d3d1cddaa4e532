# The LEAP calibration curve (analysis/README.md §8): Ottawa F65 at σ0 = 100 kPa, e0 = 0.608, with
# the calibrated law ottawa_f65_leap, ~3000 particles, six samples whose seeds the calibration did not
# use, at the three LEAP amplitudes (laboratory: N_U = 4.87, 14 and 97 cycles at 0.2, 0.1 and 0.05 %).
# Each CSA is time-scaled on its own to an inertial number of 1e-3 (the calibration's own setting).
#   mpirun -n 2 sgf-mc jobs/examples/leap.yaml && sgf-mc analyze leap.h5
# Cost, measured: about 2.5 core-minutes per sample (15 tests in about 13 core-minutes); the results are
# in jobs/examples/calibration-report/. With `contact: {file: paper_table1}` instead (the paper's Table 1)
# and the paper's 0.0083 Hz, one sample took 2 h 9 min (jobs/examples/leap-report/).
schema: 1

campaign:
  name: leap
  seed: 1602

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 6
  particles: 3000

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

checkpoint:
  interval_s: 300
