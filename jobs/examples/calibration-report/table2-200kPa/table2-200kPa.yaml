# The paper's Table 2 at full size: θ of the Allotey–El Naggar degradation at nine strain amplitudes,
# 0.05–0.4 %, at σ0 = 200 kPa, e0 = 0.608, with the calibrated law ottawa_f65_leap, on four ~3000-particle
# samples; each CSA time-scaled on its own to I = 1e-3 (the calibration's setting).
#   mpirun -n 2 sgf-mc jobs/examples/table2-200kPa.yaml && sgf-mc analyze table2-200kPa.h5
# Cost, measured (jobs/examples/calibration-report/): see the report; one task per sample (its nine
# tests in turn), so up to four ranks work. Checkpoints every 10 minutes; resume with the same command.
# With `contact: {file: paper_table1}` and the paper's 0.0083 Hz (the earlier version of this file),
# four tests per sample run to the 300-cycle cap: 12–20 core-hours per pressure.
# jobs/examples/table2-small-200kPa.yaml is the minutes-long variant (300 particles, I = 5e-3).
# The θ table of the report is Table 2; amplitudes whose tests never liquefy have no θ (censored).
schema: 1

campaign:
  name: table2-200kPa
  seed: 5

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 4
  particles: 3000

contact: {file: ottawa_f65_leap}

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4]
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3
  scale_each_csa: true

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 600
