# The paper's Monte Carlo study: Ottawa F65 at σ0 = 200 kPa, e0 = 0.608, five COV levels with 30
# realizations each and 50 at COV = 0.1 (170 samples), each tested at CSA 0.1, 0.2 and 0.4 % (510 tests)
# with the calibrated law ottawa_f65_leap ({file: paper_table1} for the paper's Table 1), ~3000
# particles, f = 0.0083 Hz and ρ = 1e13 kg/m³.
#   mpirun -n 64 sgf-mc jobs/examples/paper.yaml      (cluster-sized: see jobs/slurm/campaign.sbatch)
#   sgf-mc analyze paper.h5                           (tables, fatigue curves, histograms, ensembles)
# Cost (`sgf-mc check`): ~42,000 steps per cycle at 0.0083 Hz with this stiffness; at 20 cycles per test
# 1.3e12 particle-steps, about 2.5 core-days; the calibrated law's N_U (4-18 cycles, plus 3 after) make
# it about half that. Time-scaled per CSA to I = 1e-3 (`test.time_scaling: frequency`,
# `target_inertial_number: 1.0e-3`, `scale_each_csa: true`) it costs about a quarter, within 2.2 % on
# N_U (jobs/examples/convergence-inertial-report/). jobs/examples/paper-small.yaml: the same shape in minutes.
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
