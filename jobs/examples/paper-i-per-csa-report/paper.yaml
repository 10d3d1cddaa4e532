# The paper's Monte Carlo study: Ottawa F65 at σ0 = 200 kPa, e0 = 0.608, five COV levels with 30
# realizations each and 50 at COV = 0.1 (170 samples), each tested at CSA 0.1, 0.2 and 0.4 % (510 tests)
# with the calibrated law ottawa_f65_leap ({file: paper_table1} for the paper's Table 1), ~3000
# particles and ρ = 1e13 kg/m³ (the paper loads at f = 0.0083 Hz; see the cost below).
#   mpirun -n 64 sgf-mc jobs/examples/paper.yaml      (cluster-sized: see jobs/slurm/campaign.sbatch)
#   sgf-mc analyze paper.h5                           (tables, fatigue curves, histograms, ensembles)
# Cost (`sgf-mc check`): each CSA time-scaled to I = 1e-3 (the default; within 2.1 % of the paper's time
# scale on N_U, jobs/examples/convergence-report/), the test at c = 0.7, 8.2 cycles per test on average
# and 70,000 consolidation steps per sample: 8.4e10 particle-steps, about 2.3 h on one core. Measured,
# the whole sweep (jobs/examples/paper-report/): 8.28e10 particle-steps, 2.81 CPU-hours, 1 h 43 min wall
# with `mpirun -n 2` on a 2-core machine shared with builds; a 40-sample fraction on 2 idle cores
# (jobs/examples/paper-idle-report/) ran at 1.02e7 particle-steps per CPU-second, which puts the whole
# sweep at about 1 h 9 min there (extrapolated). `frequency_Hz: 0.0083`
# instead gives the paper's own time scale at about 3x the cost.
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
  # the default loading: each CSA time-scaled to I = 1e-3 (convergence-report/); `frequency_Hz: 0.0083`
  # instead gives the paper's own time scale at about 4x the cost
  max_cycles: 200

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 600
