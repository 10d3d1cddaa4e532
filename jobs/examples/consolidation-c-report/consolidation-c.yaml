# The consolidation's time step at c = 0.7 instead of 0.5 (numerics.time_step_factor; the test keeps its
# c = 0.7), on the paper sweep's 30 COV-0 realizations (the same seeds: the same PSD, radii and cloud),
# against those realizations of jobs/examples/paper.yaml as run (paper-report/). Ottawa F65, 200 kPa,
# e0 0.608, the calibrated law, 3000 particles, CSA 0.1, 0.2 and 0.4 % each time-scaled to I = 1e-3.
schema: 1

campaign:
  name: consolidation-c
  seed: 20240501

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 30
  particles: 3000

contact:
  file: ottawa_f65_leap

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.1, 0.2, 0.4]
  max_cycles: 200
  time_step_factor: 0.7

numerics:
  density_kg_m3: 1.0e13
  time_step_factor: 0.7

checkpoint:
  interval_s: 600
