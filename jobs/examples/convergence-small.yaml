# Error against run time in minutes (analysis/README.md §9): jobs/examples/convergence.yaml's ladders on 300-particle
# samples at CSA 0.4 %, 8 seeds per setting. The settings vary one at a time around the campaign's own
# (c = 0.5, I = 5e-3, 300 particles, skin 0.3), every setting on the same 8 samples.
#   mpirun -n 2 sgf-mc jobs/examples/convergence-small.yaml && sgf-mc analyze convergence-small.h5
schema: 1

campaign:
  name: convergence-small
  type: convergence
  seed: 3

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
  csa_percent: [0.4]
  max_cycles: 100
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 2.0e-2

checkpoint:
  interval_s: 0

convergence:
  seeds: 8
  settings:
    - {name: time_step_factor, values: [0.25, 0.5, 0.8]}
    - {name: target_inertial_number, values: [1.25e-3, 2.5e-3, 5.0e-3, 1.0e-2]}
    - {name: particles, values: [150, 300, 600]}
    - {name: skin_factor, values: [0.15, 0.3, 0.6]}
