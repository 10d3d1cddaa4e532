# The small built-in example: `mpirun -n 2 build/sgf-mc jobs/examples/quick.yaml`.
# Sized to finish in a few minutes on 2 cores once the farm exists (`sgf-mc check` prints the
# estimate): 300 particles, 2 COV levels x 3 realizations = 6 samples, x 2 CSAs = 12 tests.
# Every key not written here takes its default (io/campaign-reference.md).
schema: 1

campaign:
  name: quick
  seed: 20250611
  output: quick.h5              # relative to this file's folder; `--output PATH` overrides it

material:
  file: ottawa_f65              # built-in: io/materials/ottawa_f65.yaml (Ottawa F65, 20 sieves)

sample:
  cov: [0, 0.05]
  realizations: 3
  particles: 300                # the paper's converged RVE has about 3000

contact:
  file: ottawa_f65_leap         # calibrated at full size (jobs/examples/calibration-report/)

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.2, 0.4]
  max_cycles: 60
  # Time scaling: the paper's 0.0083 Hz at density 1e13 needs about 17,000 steps per cycle.
  # Here the frequency is raised until the largest CSA reaches an inertial number of 5e-3
  # (f about 0.1 Hz, about 1,400 steps per cycle): twelve times faster, and no longer
  # quasi-static by the usual 1e-3 rule, so the limit is raised explicitly below. Good enough to
  # exercise the pipeline; not for numbers worth publishing.
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  inertial_limit: 1.0e-2

checkpoint:
  interval_s: 0                 # tests this short are not worth checkpointing
