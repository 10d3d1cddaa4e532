# As run on 2026-12-13 for jobs/examples/leap-report/: leap.yaml with contact.combination: harmonic_mean,
# CSA 0.2 and 0.1 %, a 150-cycle cap. Results: leap-harmonic-0.2-0.1.json.
# The deterministic Ottawa F65 calibration curve (analysis/README.md §8): the paper's Table 1
# parameters, about 3000 particles, σ0 = 100 kPa, e0 = 0.608, at the three LEAP amplitudes
# (laboratory: N_U = 4.87, 14 and 97 cycles at CSA 0.2, 0.1 and 0.05 %).
#   sgf-mc triaxial jobs/examples/leap.yaml          (one sample, consolidated once, three tests)
# Cost on one core of this machine class: about 17,000 steps per cycle at f = 0.0083 Hz and
# ρ = 1e13 kg/m³; 3000 particles at ~6e6 particle-steps/s is ~8 s per cycle, so the three tests take
# 30–60 minutes depending on how many cycles each needs (up to the 300-cycle cap).
# jobs/examples/leap-small.yaml is the time-scaled variant that runs in minutes.
schema: 1

campaign:
  name: leap-harmonic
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
  combination: harmonic_mean

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.2, 0.1]
  frequency_Hz: 0.0083
  max_cycles: 150

numerics:
  density_kg_m3: 1.0e13
