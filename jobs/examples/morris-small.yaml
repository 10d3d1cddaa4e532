# jobs/examples/morris.yaml in minutes: the same five parameters, ranges and levels, but r = 4
# trajectories (24 points instead of 300), 300 particles instead of 3000, the loading frequency
# raised to an inertial number of 5e-3, CSA 0.2 and 0.4 % only, and a 150-cycle cap. Four trajectories
# rank the parameters only roughly (the μ* intervals say how roughly); the point is the pipeline.
#   mpirun -n 2 sgf-mc jobs/examples/morris-small.yaml && sgf-mc analyze morris-small.h5
schema: 1

campaign:
  name: morris-small
  type: morris
  seed: 7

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
  csa_percent: [0.2, 0.4]
  max_cycles: 150
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2

checkpoint:
  interval_s: 0

morris:
  trajectories: 4
  levels: 6
  seeds: 1
  parameters:
    - {name: k_per_m, lo: 1.0e7, hi: 5.0e7}
    - {name: friction_deg, lo: 10, hi: 35}
    - {name: eta_r, lo: 0, hi: 0.4}
    - {name: alpha_r, lo: 0, hi: 3}
    - {name: shear_ratio, lo: 0.15, hi: 0.3}
