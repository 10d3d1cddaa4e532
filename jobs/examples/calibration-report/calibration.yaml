# The LEAP calibration at full size (core/README.md): k, μ, α_r and η_r (υ = 0.2 fixed) against the LEAP
# cycles to liquefaction of Ottawa F65 at e0 = 0.608, σ0 = 100 kPa (4.87, 14 and 97 at 0.2, 0.1 and 0.05 %)
# and against the first cycle's stress, the paper's fatigue line CSR = 1.049 − 0.286·log10 N_U at those
# N_U (0.852, 0.721, 0.481), ~3000 particles, two samples per evaluation (the same at every point).
# Gauss–Newton on the residuals: a first model of 5 points (the start and one step per parameter), then
# one point per iteration. Each CSA is time-scaled on its own to an inertial number of 1e-3, and a test
# ends at its target's cap (about three times the target) once its evaluation is decided.
#   mpirun -n 2 sgf-mc jobs/examples/calibration.yaml      (report in calibration-calibration/)
# Start: chosen from a first run's six points (jobs/examples/calibration-report/surface.csv).
# Cost, measured 2026-12-18: 12 evaluations x 2 samples in 43 min on 2 cores (1.4 core-hours; about
# 2 core-minutes per sample and evaluation, consolidation 20-30 s of it). The result ships as
# io/materials/laws/ottawa_f65_leap.yaml; history and validation in jobs/examples/calibration-report/.
schema: 1

campaign:
  name: calibration
  type: calibrate
  seed: 1601

material:
  file: ottawa_f65

sample:
  cov: [0]
  particles: 3000

contact: {k_per_m: 5.6e7, alpha_r: 3, friction_deg: 10.5, eta_r: 0.18, shear_ratio: 0.2}

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  max_cycles: 300
  time_scaling: frequency
  target_inertial_number: 1.0e-3
  scale_each_csa: true

numerics:
  density_kg_m3: 1.0e13

checkpoint:
  interval_s: 300

calibrate:
  method: gauss_newton
  trust_radius: 0.1
  size_tolerance: 0.02
  seeds: 2
  max_evaluations: 12
  parameters:
    - {name: k_per_m, lo: 2.0e7, hi: 1.6e8, start: 5.6e7, log: true}
    - {name: friction_deg, lo: 5, hi: 30, start: 10.5}
    - {name: alpha_r, lo: 0.5, hi: 6, start: 3}
    - {name: eta_r, lo: 0.02, hi: 0.4, start: 0.18, log: true}
  targets:
    - {csa_percent: 0.2, cycles: 4.87, csr: 0.852, csr_weight: 4, max_cycles: 20}
    - {csa_percent: 0.1, cycles: 14, csr: 0.721, csr_weight: 4, max_cycles: 45}
    - {csa_percent: 0.05, cycles: 97, csr: 0.481, csr_weight: 4, max_cycles: 250}
