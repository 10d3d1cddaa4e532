# One Ottawa F65 sample of about 1000 particles consolidated to 100 kPa at e0 = 0.608 (core/README.md §4),
# then one LEAP calibration test (CSA 0.2 %, 4.87 cycles to liquefaction in the laboratory).
# The consolidated packing is stored, for inspection and for reuse as a starting point.
schema: 1

campaign:
  name: consolidation
  seed: 1

material:
  file: ottawa_f65

sample:
  cov: [0]                      # the target curve itself
  realizations: 1
  particles: 1000

consolidation:
  sigma0_kPa: 100
  e0: 0.608
  initial_friction_deg: 30      # compress with friction, then lower it until e <= e0:
  friction_factor: 0.7          # tan(friction) x 0.7 per stage (or friction_step_deg: 1 for 1-degree steps)
  pressure_tolerance: 0.01
  unbalanced_tolerance: 1.0e-3

test:
  csa_percent: [0.2]

outputs:
  packings: true
