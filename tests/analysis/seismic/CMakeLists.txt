# Known answers for analysis/seismic (analysis/seismic/README.md): beam modes, Winkler pile, p-y springs, the IEA
# 15 MW model, Newmark energy, degradation identities; io/SeismicConfig's errors.
sgf_unit_test(test_seismic_beam SOURCES test_beam.cc LIBS sgf_seismic LABELS unit)
sgf_unit_test(test_seismic_springs SOURCES test_py_spring.cc LIBS sgf_seismic LABELS unit)
sgf_unit_test(test_seismic_run SOURCES test_seismic_run.cc LIBS sgf_seismic LABELS unit)
sgf_unit_test(test_seismic_config SOURCES test_seismic_config.cc LIBS sgf_seismic LABELS unit)
target_compile_definitions(test_seismic_run PRIVATE SGF_TURBINE_FILE="${PROJECT_SOURCE_DIR}/analysis/seismic/turbines/iea15mw_monopile.yaml")
target_compile_definitions(test_seismic_config PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sgf_unit_test(test_seismic_study SOURCES test_seismic_study.cc LIBS sgf_seismic LABELS unit)
