sgf_unit_test(test_analysis_fatigue SOURCES test_fatigue_models.cc LIBS sgf_analysis LABELS unit)
