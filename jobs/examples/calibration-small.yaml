# jobs/examples/calibration.yaml in minutes: two free parameters (k and μ; α_r = 3, η_r = 0.1 fixed),
# 300 particles, the loading frequency raised to an inertial number of 5e-3, two samples per
# evaluation, Gauss-Newton on the N_U and CSR residuals with a budget of 10 evaluations, started from
# the paper's Table 1 (k 2e7, μ 15°). It shows the loop (history, resume, report). Measured: 4 min 51 s
# on 2 shared cores; it ends at k 5.35e7, μ 12.9° (objective 10.7 → 0.15), near the full-size
# calibration's k 5.54e7, μ 12.0° (tests/mc/calibration_small_test.sh holds it to that). At 300
# particles and I = 5e-3 its N_U are not the 3000-particle ones: the set that ships is calibration.yaml's.
#   mpirun -n 2 sgf-mc jobs/examples/calibration-small.yaml   (report in calibration-small-calibration/)
schema: 1

campaign:
  name: calibration-small
  type: calibrate
  seed: 11

material:
  file: ottawa_f65

sample:
  cov: [0]
  particles: 300

contact: {k_per_m: 2.0e7, alpha_r: 3, friction_deg: 15, eta_r: 0.1, shear_ratio: 0.2}

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  max_cycles: 150
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2

checkpoint:
  interval_s: 0

calibrate:
  method: gauss_newton
  trust_radius: 0.15
  seeds: 2
  max_evaluations: 10
  size_tolerance: 1.0e-2
  parameters:
    - {name: k_per_m, lo: 5.0e6, hi: 1.0e8, start: 2.0e7, log: true}
    - {name: friction_deg, lo: 5, hi: 35, start: 15}
  targets:
    - {csa_percent: 0.2, cycles: 4.87, csr: 0.852, csr_weight: 1}
    - {csa_percent: 0.1, cycles: 14, csr: 0.721, csr_weight: 1}
    - {csa_percent: 0.05, cycles: 97, csr: 0.481, csr_weight: 1}
