# Validation of the calibrated law at σ0 = 200 kPa, e0 = 0.604 against Vasko's strain-controlled tests
# on Ottawa F65 (N_U = 9, 7 and 4 cycles at CSA 0.1, 0.2 and 0.4 %; the paper's fatigue line there is
# k_s = 0.313, S1 = 1.093), ~3000 particles, six samples, each CSA time-scaled to I = 1e-3.
#   mpirun -n 2 sgf-mc jobs/examples/validation-200kPa.yaml && sgf-mc analyze validation-200kPa.h5
# Cost, measured: about 3 core-minutes per sample; results in jobs/examples/calibration-report/.
schema: 1

campaign:
  name: validation-200kPa
  seed: 1603

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 6
  particles: 3000

contact:
  file: ottawa_f65_leap

consolidation:
  sigma0_kPa: 200
  e0: 0.604

test:
  csa_percent: [0.1, 0.2, 0.4]
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3
  scale_each_csa: true

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 300
