# The paper's Table 2 in minutes: θ of the Allotey–El Naggar degradation at nine strain
# amplitudes, 0.05–0.4 %, at σ0 = 100 kPa, e0 = 0.608, the calibrated law ottawa_f65_leap, on three
# 300-particle samples at I = 5e-3 with a 150-cycle cap (the paper: one ~3000-particle sample at
# 0.0083 Hz; the full-size campaign, table2-100kPa.yaml, takes about 13 minutes on 2 cores).
#   mpirun -n 2 sgf-mc jobs/examples/table2-small-100kPa.yaml && sgf-mc analyze table2-small-100kPa.h5
# The θ table of the report is Table 2; amplitudes whose tests never liquefy have no θ (censored).
schema: 1

campaign:
  name: table2-small-100kPa
  seed: 5

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 3
  particles: 300

contact: {file: ottawa_f65_leap}

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4]
  max_cycles: 150
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2

checkpoint:
  interval_s: 0
