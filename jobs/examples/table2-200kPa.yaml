# The paper's Table 2 at full size (issue 5): θ of the Allotey–El Naggar degradation at nine strain
# amplitudes, 0.05–0.4 %, at σ0 = 200 kPa, e0 = 0.608, the paper's Table 1 parameters, on three
# ~3000-particle samples at the paper's 0.0083 Hz and ρ = 1e13 (about 17,000 steps per cycle).
#   mpirun -n 4 sgf-mc jobs/examples/table2-200kPa.yaml && sgf-mc analyze table2-200kPa.h5
# Cost (sgf-mc check prints the bounds): at most 1.4e11 particle-steps per sample (every test to the
# 300-cycle cap), 6–8 core-hours. The Table 1 parameters do not liquefy below 0.125–0.15 %, so about
# four tests per sample run to the cap and the rest stop after 15–120 cycles: about 4 core-hours per
# sample, 12–20 core-hours in all. One task per sample, so up to three ranks work. Checkpoints
# every 10 minutes; resume with the same command. jobs/examples/table2-small-200kPa.yaml is the
# four-minute variant (300 particles, I = 5e-3, 150-cycle cap) whose numbers are in the README.
# The θ table of the report is Table 2; amplitudes whose tests never liquefy have no θ (censored).
schema: 1

campaign:
  name: table2-200kPa
  seed: 5

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 3
  particles: 3000

contact: {k_per_m: 2.0e7, alpha_r: 3, friction_deg: 15, eta_r: 0.1, shear_ratio: 0.2}

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4]
  frequency_Hz: 0.0083
  max_cycles: 300

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 600
