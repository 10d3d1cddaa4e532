sgf_unit_test(test_core_contact_law SOURCES test_contact_law.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_periodic SOURCES test_periodic_cell.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_stress SOURCES test_stress.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_engine SOURCES test_engine.cc LIBS sgf_core LABELS unit)
