# Ottawa F65 calibrated at full size against the LEAP strain-controlled tests (σ0 = 100 kPa, e0 = 0.608:
# N_U = 4.87, 14 and 97 cycles at CSA 0.2, 0.1 and 0.05 %) and the paper's fatigue line at those N_U
# (CSR 0.852, 0.721, 0.481). The default law of every example that claims to be the paper's.
# Provenance: jobs/examples/calibration.yaml as run (jobs/examples/calibration-report/calibration.yaml),
# campaign seed 1601, realizations 0 and 1 (common to every point), ~3000 particles, each CSA time-scaled
# to I = 1e-3; Gauss-Newton, 12 evaluations, the best at evaluation 5 (objective 0.112: N_U 5.25, 12.5,
# 74.1; CSR 0.814, 0.681, 0.491). History: jobs/examples/calibration-report/history.csv. Cost: 12
# evaluations x 2 samples in 41 min on 2 cores (1.4 core-hours). Validated on fresh seeds at 100 and
# 200 kPa in jobs/examples/calibration-report/README.md. Values rounded to 4 digits from the evaluated point.
name: ottawa_f65_leap
description: Ottawa F65, calibrated to LEAP at 3000 particles (k, mu, alpha_r, eta_r)
contact:
  law: pressure_scaled
  k_per_m: 5.535e7
  combination: series
  shear_ratio: 0.2
  friction_deg: 12.01
  rolling: true
  alpha_r: 3.24
  eta_r: 0.1642
