# The paper's Morris global sensitivity study (analysis/README.md §7): r = 50 trajectories over
# p = 5 parameters (k, μ, η_r, α_r, υ = k_t/k_n) with l = 6 levels, N_U and CSR at CSA 0.1, 0.2 and
# 0.4 %, Ottawa F65 at 100 kPa and e0 = 0.608, ~3000 particles at the paper's f = 0.0083 Hz.
#   mpirun -n 64 sgf-mc jobs/examples/morris.yaml && sgf-mc analyze morris.h5
# Every point is tested on the same sample (seeds: 1; common random numbers), consolidated anew with
# its own contact law to the same σ0 and e0.
# Cost: 50 x 6 = 300 points x 3 tests; at ~20 cycles per test and ~8 s per cycle on one core (3000
# particles) that is ~40 core-hours, up to 10x more where tests run to the cycle cap (small μ or
# small CSA). The paper's 4-parameter variant fixes υ = 0.2: delete its line below (and set
# contact.shear_ratio). jobs/examples/morris-small.yaml runs the same design shape in minutes.
schema: 1

campaign:
  name: morris
  type: morris
  seed: 7

material:
  file: ottawa_f65

sample:
  cov: [0]
  particles: 3000

contact: {k_per_m: 2.0e7, alpha_r: 3, friction_deg: 15, eta_r: 0.1, shear_ratio: 0.2}

consolidation:
  sigma0_kPa: 100
  e0: 0.608

test:
  csa_percent: [0.1, 0.2, 0.4]
  frequency_Hz: 0.0083
  max_cycles: 200

numerics:
  density_kg_m3: 1.0e13

morris:
  trajectories: 50
  levels: 6
  seeds: 1
  parameters:                   # the paper's ranges (analysis/README.md §7; υ's is read, the paper's is garbled)
    - {name: k_per_m, lo: 1.0e7, hi: 5.0e7}
    - {name: friction_deg, lo: 10, hi: 35}
    - {name: eta_r, lo: 0, hi: 0.4}
    - {name: alpha_r, lo: 0, hi: 3}
    - {name: shear_ratio, lo: 0.15, hi: 0.3}
