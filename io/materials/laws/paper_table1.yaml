# The paper's Table 1 (Tombari & Maksimov 2025) as core/README.md reads it: k_i = 2·k·σ0·r_i² in series.
# Measured at 3000 particles, 100 kPa, e0 0.608 (jobs/examples/leap-report/): N_U 57.7 at CSA 0.2 %, and
# no liquefaction within 300 cycles at 0.1 and 0.05 % (LEAP: 4.87, 14, 97). Kept as a named alternative
# to the calibrated ottawa_f65_leap.
name: paper_table1
description: Tombari & Maksimov (2025), Table 1
contact:
  law: pressure_scaled
  k_per_m: 2.0e7
  combination: series
  shear_ratio: 0.2
  friction_deg: 15
  rolling: true
  alpha_r: 3
  eta_r: 0.1
