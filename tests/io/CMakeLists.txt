# io: the campaign schema (unit tests of the loader, and the bad-input suite through the real binary).
sgf_unit_test(test_io_campaign SOURCES test_campaign.cc LIBS sgf_io sgf_hdf5 LABELS unit)
target_compile_definitions(test_io_campaign PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SGF_MC_BINARY="$<TARGET_FILE:sgf-mc>")

sgf_unit_test(test_io_bad_input SOURCES test_bad_input.cc LIBS sgf_io sgf_hdf5 LABELS unit)
target_compile_definitions(test_io_bad_input PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SGF_MC_BINARY="$<TARGET_FILE:sgf-mc>")
add_dependencies(test_io_bad_input sgf-mc)

sgf_unit_test(test_io_run_mpi SOURCES test_run_mpi.cc LIBS sgf_io sgf_hdf5 LABELS mpi)
target_compile_definitions(test_io_run_mpi PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SGF_MC_BINARY="$<TARGET_FILE:sgf-mc>" SGF_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(test_io_run_mpi sgf-mc)

sgf_unit_test(test_io_vtk_export SOURCES test_vtk_export.cc LIBS sgf_io LABELS unit)
sgf_unit_test(test_io_packing_text SOURCES test_packing_text.cc LIBS sgf_io LABELS unit)

# 2,000 mutants of every example campaign and the seismic file through `check`: exit 0/1/2 only, one
# "sgf-mc: " first line, nothing written.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME test_io_fuzz_campaigns
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_campaigns.py $<TARGET_FILE:sgf-mc>
                 ${PROJECT_SOURCE_DIR}/jobs/examples 2000)
set_tests_properties(test_io_fuzz_campaigns PROPERTIES LABELS fuzz TIMEOUT 900)

sgf_unit_test(test_io_number_text SOURCES test_number_text.cc LIBS sgf_io LABELS unit)
