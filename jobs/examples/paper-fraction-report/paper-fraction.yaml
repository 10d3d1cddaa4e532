# A stated fraction of the paper's sweep (jobs/examples/paper.yaml), run end to end on 2 cores to measure
# its cost against sgf-mc check's estimate: the first realization of each COV level and the
# second of COV 0 (6 of 170 samples, 18 of 510 tests; the same seeds as paper.yaml), each CSA time-scaled to I = 1e-3.
#   mpirun -n 2 sgf-mc jobs/examples/paper-fraction-report/paper-fraction.yaml
schema: 1

campaign:
  name: paper-fraction
  seed: 20240501

material:
  file: ottawa_f65

sample:
  cov: [0, 0.005, 0.01, 0.05, 0.1]
  realizations: [2, 1, 1, 1, 1]     # the first of each level of paper.yaml (same seeds), 2 at COV 0
  particles: 3000

contact:
  file: ottawa_f65_leap         # calibrated at full size (calibration-report/); {file: paper_table1} is Table 1

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.1, 0.2, 0.4]
  time_scaling: frequency        # each CSA at I = 1e-3 (the error study)
  target_inertial_number: 1.0e-3
  scale_each_csa: true
  max_cycles: 200

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 600
