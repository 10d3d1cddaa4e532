# Ottawa F65 calibrated at full size against the LEAP strain-controlled tests (σ0 = 100 kPa, e0 = 0.608:
# N_U = 4.87, 14 and 97 cycles at CSA 0.2, 0.1 and 0.05 %) and the paper's fatigue line at those N_U
# (CSR 0.852, 0.721, 0.481). The default law of every example that claims to be the paper's; the
# paper's Table 1 is paper_table1. Validation on fresh samples at 100 and 200 kPa:
# jobs/examples/calibration-report/README.md. Values rounded to 4 digits from the evaluated point.
name: ottawa_f65_leap
description: Ottawa F65, calibrated to LEAP at 3000 particles (k, mu, alpha_r, eta_r; shear ratio fixed)
provenance:
  campaign: jobs/examples/calibration-report/calibration.yaml (jobs/examples/calibration.yaml as run)
  seeds: campaign seed 1601, realizations 0 and 1 at every point (common random numbers)
  particles: 3000
  time_scaling: each CSA at an inertial number of 1e-3
  method: Gauss-Newton, 12 evaluations, best at evaluation 11
  objective: 0.0557 (start 0.835)
  at_the_calibration_samples: N_U 5.41, 12.8, 82.9; CSR 0.830, 0.691, 0.494
  history: jobs/examples/calibration-report/history.csv
  cost: 43 min on 2 cores (1.4 core-hours), 2026-12-18
contact:
  law: pressure_scaled
  k_per_m: 5.535e7
  combination: series
  shear_ratio: 0.2
  friction_deg: 12.01
  rolling: true
  alpha_r: 3.24
  eta_r: 0.1642
