sgf_unit_test(test_core SOURCES test_contact_law.cc LIBS sgf_core LABELS unit)
