# The seismic monopile example (analysis/seismic/README.md): the IEA 15 MW monopile turbine on degrading
# API sand p-y springs under a short and a long synthetic Kanai–Tajimi event at 0.25 g, one run per
# ensemble realization plus the ensemble-mean baseline and the non-degrading run.
#   mpirun -n 2 build/sgf-mc seismic jobs/examples/seismic.yaml [--out DIR] [--realizations N]
# Every key not written here takes its default; the commented lines show the defaults.
#
# The ensemble, seismic-ensemble.csv, is the `ensemble.csv` that `sgf-mc analyze` wrote for the DEM
# campaign jobs/examples/paper-small.yaml on the calibrated law ottawa_f65_leap (600 particles,
# time-scaled: jobs/examples/paper-small-report/README.md); its COV = 0.05 level, the paper's, has 6 usable
# realizations. The paper's full COV = 0.05 ensemble comes from jobs/examples/paper.yaml; any file
# with the columns cov,realization,ks,s1,delta_f,theta_csa<A>,nu_csa<A> works. Rows with NaN k_s, S1
# or θ are skipped and counted. Measured: 8.6 s on 2 cores (jobs/examples/seismic-report/).
schema: 1

seismic:
  name: iea15mw-example
  output: seismic-out           # folder, relative to this file's folder; `--out DIR` overrides it

turbine:
  file: iea15mw_monopile        # built-in: analysis/seismic/turbines/iea15mw_monopile.yaml

soil:
  friction_angle_deg: 35        # API sand (drained Ottawa F65 at e ≈ 0.6 peaks at 37–39°)
  shear_modulus_MPa: 140        # the paper's G, for the radiation dashpots, the site response and the k check
  density_kg_m3: 2000           # saturated; γ′ = (ρ − ρ_w)·g
  # poisson: 0.3
  # water_density_kg_m3: 1025
  # loading: cyclic             # API A = 0.9 (static: 3 − 0.8 z/D ≥ 0.9)
  # subgrade_modulus_MN_m3: ... # default: the API/DNV chart for φ′ (21 MN/m³ at 35°)
  spring: pysimple1             # pysimple1 | api_elastic | linear
  # pysimple1_c: 0.5
  # pysimple1_n: 2
  # pysimple1_cr: 0.2
  # radiation_damping: true
  # site_response: true         # false: the record itself at every spring (uniform input)
  # site_damping_ratio: 0.05
  # column_depth_m: 0           # 0: the pile's embedment (45 m)
  # base_shear_wave_speed_m_s: 760
  # base_density_kg_m3: 2200
  # base_damping_ratio: 0.01
  # input: outcrop              # outcrop | within

structure:
  # element_length_embedded_m: 1.0   # spring spacing
  # element_length_m: 2.5
  damping_ratio: 0.014          # Rayleigh, at the two modes below (structure on the springs' initial stiffness)
  damping_modes: [1, 2]         # first and second fore-aft bending modes
  # gravity_stiffness: true
  # added_mass_coefficient: 1.0
  # internal_water: false
  # foundation: springs         # springs | fixed (clamped at the mudline)

degradation:
  ensemble: seismic-ensemble.csv
  cov: 0.05                     # the paper's level (6 usable realizations here)
  csa_percent: 0.2              # θ at this CSA (the paper's choice)
  # delta_f: 0.05               # overrides the ensemble's δ_f when given
  # csr_threshold: 0.05         # cycles below this CSR do no damage
  # realizations: 0             # 0: every usable row; `--realizations N` overrides

events:
  - {name: short, synthetic: short, pga_g: 0.25, seed: 1}   # 20 s, strong motion 2–12 s
  - {name: long, synthetic: long, pga_g: 0.25, seed: 2}     # 70 s, strong motion 4–54 s
  # - {name: kobe, at2: RSN1111_KOBE_NIS000.AT2, pga_g: 0.25}

analysis:
  # wohler_exponent: 4
  # equivalent_cycles: 2.0e+8
  # percentiles: [5, 50, 95]
  # histogram_bins: 0           # 0: Sturges

numerics:
  # substeps: 1                 # time steps per record sample (the synthetic dt is 0.005 s)
  # tolerance: 1.0e-8
  # max_iterations: 30
  # max_halvings: 8
  # tail_s: 0

outputs:
  # histories: true
  # plots: true
