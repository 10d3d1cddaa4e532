# The regression tier (tests/mc/test_regression_packing.cc): a cyclic test on a shipped packing
# (packing-500.txt: 500 grains of Ottawa F65 at σ0 = 100 kPa, e = 0.6075, made once by
# `sgf-mc triaxial --export-packing`) with a fixed law written out here, not taken from a law file,
# so that a recalibration elsewhere does not move it. The packing is kept as it is (zero contact
# history, constant volume until p settles), then one large CSA with a time-scaled frequency.
schema: 1
campaign: {name: regression-500}
material: {file: ottawa_f65}
sample: {packing: packing-500.txt, packing_format: sgf}
contact: {law: pressure_scaled, k_per_m: 5.54e7, combination: series, shear_ratio: 0.2, friction_deg: 12,
          rolling: true, alpha_r: 3.24, eta_r: 0.164}
consolidation: {sigma0_kPa: 100, mode: as_is, restabilise_steps: 20000}
test: {csa_percent: [0.4], max_cycles: 12, cycles_after_first: 1, time_scaling: frequency,
       target_inertial_number: 5.0e-3}
numerics: {inertial_limit: 1.0e-2}
checkpoint: {interval_s: 0}
