sgf_unit_test(test_core_contact_law SOURCES test_contact_law.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_periodic SOURCES test_periodic_cell.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_stress SOURCES test_stress.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_engine SOURCES test_engine.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_consolidation SOURCES test_consolidation.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_cyclic SOURCES test_cyclic_test.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_psd SOURCES test_psd.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_sample_generator SOURCES test_sample_generator.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_stability SOURCES test_stability.cc LIBS sgf_core LABELS stability)
sgf_unit_test(test_core_partition SOURCES test_partition.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_contact_batch SOURCES test_contact_batch.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_integrator_clones SOURCES test_integrator_clones.cc LIBS sgf_core LABELS unit)
sgf_unit_test(test_core_portable_math SOURCES test_portable_math.cc LIBS sgf_core LABELS unit)

# The engine imports no libm function whose bits depend on the CPU or the glibc release (PortableMath.h).
add_test(NAME test_core_imports_no_cpu_dependent_math
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/core_imports_test.sh $<TARGET_FILE:sgf_core>)
set_tests_properties(test_core_imports_no_cpu_dependent_math PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
