# The paper's Monte Carlo study in minutes: the shape of jobs/examples/paper.yaml (Ottawa F65,
# σ0 = 200 kPa, e0 = 0.608, COV 0 / 0.005 / 0.01 / 0.05 / 0.1, CSA 0.1 / 0.2 / 0.4 %, the calibrated law
# ottawa_f65_leap) with 600 particles instead of 3000, 6 realizations per level (10 at COV = 0.1)
# instead of 30 (50), and the loading frequency raised until the largest CSA reaches I = 5e-3. Each of
# those three choices makes the numbers noisier or biased (jobs/examples/paper-small-report/README.md):
# this is the pipeline end to end, not the paper's result. Measured: 3 min 43 s on 2 cores.
#   mpirun -n 2 sgf-mc jobs/examples/paper-small.yaml && sgf-mc analyze paper-small.h5
schema: 1

campaign:
  name: paper-small
  seed: 20240501

material:
  file: ottawa_f65

sample:
  cov: [0, 0.005, 0.01, 0.05, 0.1]
  realizations: [6, 6, 6, 6, 10]
  particles: 600

contact:
  file: ottawa_f65_leap         # calibrated at full size; {file: paper_table1} is the paper's Table 1

consolidation:
  sigma0_kPa: 200
  e0: 0.608

test:
  csa_percent: [0.1, 0.2, 0.4]
  max_cycles: 60
  time_scaling: frequency
  target_inertial_number: 5.0e-3
  scale_each_csa: false        # one frequency for every CSA, from the largest (the default scales each)

numerics:
  density_kg_m3: 1.0e13
  inertial_limit: 1.0e-2

checkpoint:
  interval_s: 0
