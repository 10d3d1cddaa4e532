# As run on 2026-12-13 for jobs/examples/leap-report/: validation-200kPa.yaml with only CSA 0.4 and 0.2 %
# (the same consolidated sample; 0.1 % ran alone on it: validation-200kPa-0.1.json). Results: validation-200kPa-0.4-0.2.json.
# Validation at σ0 = 200 kPa, e0 = 0.604 (analysis/README.md §8; Vasko 2015:
# N_U = 9, 7 and 4 cycles at CSA 0.1, 0.2 and 0.4 %). Put a calibration's values (calibration-calibration/
# report.md) into the contact section, then `sgf-mc triaxial jobs/examples/validation-200kPa.yaml`.
# Cost: as jobs/examples/leap.yaml, about 30–60 core-minutes.
schema: 1

campaign:
  name: validation-200kPa-fast
  seed: 1

material:
  file: ottawa_f65

sample:
  cov: [0]
  realizations: 1
  particles: 3000

contact:                        # the paper's Table 1 (io/materials/laws/paper_table1.yaml)
  k_per_m: 2.0e7
  alpha_r: 3
  friction_deg: 15
  eta_r: 0.1
  shear_ratio: 0.2

consolidation:
  sigma0_kPa: 200
  e0: 0.604

test:
  csa_percent: [0.4, 0.2]
  frequency_Hz: 0.0083
  max_cycles: 300

numerics:
  density_kg_m3: 1.0e13
