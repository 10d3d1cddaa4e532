schema: 1
campaign: {name: small600, seed: 1}
material: {file: ottawa_f65}
sample: {cov: [0], realizations: 1, particles: 600}
contact: {file: ottawa_f65_leap}
consolidation: {sigma0_kPa: 100, e0: 0.608}
test: {csa_percent: [0.4], max_cycles: 30, time_scaling: frequency, target_inertial_number: 1.0e-3}
