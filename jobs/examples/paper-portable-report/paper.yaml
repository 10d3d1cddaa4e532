# The paper's Monte Carlo study: Ottawa F65 at σ0 = 200 kPa, e0 = 0.608, five COV levels with 30
# realizations each and 50 at COV = 0.1 (170 samples), each tested at CSA 0.1, 0.2 and 0.4 % (510 tests)
# with the calibrated law ottawa_f65_leap ({file: paper_table1} for the paper's Table 1), ~3000
# particles and ρ = 1e13 kg/m³ (the paper loads at f = 0.0083 Hz; see the cost below).
#   mpirun -n 64 sgf-mc jobs/examples/paper.yaml      (cluster-sized: see jobs/slurm/campaign.sbatch)
#   sgf-mc analyze paper.h5                           (tables, fatigue curves, histograms, ensembles)
# Cost (`sgf-mc check`): each CSA time-scaled on its own (the default: I = 2e-3 at 0.1 and 0.2 %, 1e-3 at
# 0.4 %; mean N_U +2.3 / +4.6 / +2.1 % from the paper's time scale, core/README.md §3), the test at
# c = 0.7, 8.2 cycles per test on average and 70,000 consolidation steps per sample: 6.8e10
# particle-steps, about 1.9 h on one core, 57 min on 2 at the reference machine's 1e7 per core-second
# (`check --rate R` prices at your machine's `bench dem --particles 3000` rate). Measured, the whole
# sweep with `mpirun -n 2` (6.70e10 particle-steps): 28 min 21 s on 2 cores of an AVX-512 machine
# (jobs/examples/paper-avx512-report/, 56 CPU-minutes), 48 min 38 s on the reference machine's 2 idle
# cores (jobs/examples/paper-fma-report/, the same results; 58 min 17 s on the engine before:
# jobs/examples/paper-i-per-csa-report/). `test.target_inertial_number: 1.0e-3` gives the former default (at 1.23x the
# cost: jobs/examples/paper-report/), `frequency_Hz: 0.0083` the paper's own time scale (about 3x).
# jobs/examples/paper-small.yaml: the same shape in minutes.
schema: 1

campaign:
  name: paper
  seed: 20240501

material:
  file: ottawa_f65

sample:
  cov: [0, 0.005, 0.01, 0.05, 0.1]
  realizations: [30, 30, 30, 30, 50]
  particles: 3000

contact:
  file: ottawa_f65_leap         # calibrated at full size (calibration-report/); {file: paper_table1} is Table 1

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.1, 0.2, 0.4]
  # the default loading: each CSA time-scaled on its own (I = 2e-3 up to 0.2 %, 1e-3 from 0.4 %);
  # `frequency_Hz: 0.0083` instead gives the paper's own time scale
  max_cycles: 200

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 600
