# Known answers for analysis/signals (analysis/seismic/README.md): rainflow (ASTM E1049-85) and DEL, ground-motion
# records (AT2 reader, scaling, synthetic), linear 1D site response.
sgf_unit_test(test_signals_rainflow SOURCES test_rainflow.cc LIBS sgf_signals LABELS unit)
sgf_unit_test(test_signals_ground_motion SOURCES test_ground_motion.cc LIBS sgf_signals LABELS unit)
sgf_unit_test(test_signals_site_response SOURCES test_site_response.cc LIBS sgf_signals LABELS unit)
