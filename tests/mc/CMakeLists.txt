# mc: the farm (plan, store through the farm, scheduling, kill/resume) with fake tasks.
add_library(sgf_mc_fake STATIC FakeTask.cc EnvironmentFaults.cc)
target_link_libraries(sgf_mc_fake PUBLIC sgf_mc)
target_include_directories(sgf_mc_fake PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Where the tests find the binaries they run (FarmTestSupport.h).
target_compile_definitions(sgf_mc_fake PUBLIC SGF_FAKE_BINARY="$<TARGET_FILE:sgf-mc-fake>"
                           SGF_MC_BINARY="$<TARGET_FILE:sgf-mc>" SGF_MPIEXEC="${MPIEXEC_EXECUTABLE}")

# The run verb with fake tasks (the same farm, store and messages).
add_executable(sgf-mc-fake fake_farm.cc)
target_link_libraries(sgf-mc-fake PRIVATE sgf_mc_fake)

set(SGF_MC_ROOT_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")

sgf_unit_test(test_mc_plan SOURCES test_task_list.cc LIBS sgf_mc_fake LABELS unit)

sgf_unit_test(test_mc_store SOURCES test_store.cc LIBS sgf_mc_fake sgf_hdf5 LABELS unit)

# Spawns sgf-mc-fake under mpiexec -n 1..3 (and the real sgf-mc for `status`).
add_executable(test_mc_farm test_farm.cc)
target_link_libraries(test_mc_farm PRIVATE sgf_mc_fake GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_farm sgf-mc sgf-mc-fake)
gtest_discover_tests(test_mc_farm PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# Damaged stores: checksums and plausibility through status --verify, analyze and a resume (sgf-mc-fake, sgf-mc).
add_executable(test_mc_store_damage test_store_damage.cc)
target_link_libraries(test_mc_store_damage PRIVATE sgf_mc_fake sgf_hdf5 GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_store_damage sgf-mc sgf-mc-fake)
gtest_discover_tests(test_mc_store_damage PROPERTIES LABELS mpi ENVIRONMENT "${SGF_MC_ROOT_ENV}" DISCOVERY_TIMEOUT 30)

# In-process farm under mpiexec at fixed rank counts.
add_executable(test_mc_farm_mpi test_farm_mpi.cc)
target_link_libraries(test_mc_farm_mpi PRIVATE sgf_mc_fake GTest::gtest)
add_dependencies(test_mc_store sgf-mc-fake)
foreach(n 2 3)
  add_test(NAME test_mc_farm_mpi_${n}
           COMMAND ${MPIEXEC_EXECUTABLE} -n ${n} --oversubscribe --mca mpi_yield_when_idle 1
                   $<TARGET_FILE:test_mc_farm_mpi>)
  set_tests_properties(test_mc_farm_mpi_${n} PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300
                       ENVIRONMENT "${SGF_MC_ROOT_ENV}")
endforeach()

# The stop contract: signals, a killed mpirun, kills during a checkpoint's write and a resume, a full
# disk, read-only stores, a failing analyze (sgf-mc-fake under mpiexec, and one real consolidation;
# label slow: about 4 min of test time on a loaded 2-core machine).
add_executable(test_mc_stop test_stop.cc)
target_link_libraries(test_mc_stop PRIVATE sgf_mc_fake GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_stop sgf-mc sgf-mc-fake)
gtest_discover_tests(test_mc_stop PROPERTIES LABELS slow PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# h5py reads a store (N_U and campaign_yaml).
add_test(NAME test_mc_h5py_reads_store
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/h5py_reads_store.py $<TARGET_FILE:sgf-mc-fake>)
set_tests_properties(test_mc_h5py_reads_store PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# jobs/slurm/campaign.sbatch on a single-node Slurm started by the test (skipped, loudly, without
# slurm-wlm and munge: exit 77).
add_test(NAME test_mc_slurm_job
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:sgf-mc-fake> $<TARGET_FILE:sgf-mc>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(test_mc_slurm_job PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600 PROCESSORS 2
                     ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# The real DEM task on small Ottawa F65 samples.
sgf_unit_test(test_mc_realization SOURCES test_realization.cc LIBS sgf_mc LABELS unit)
target_compile_definitions(test_mc_realization PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `sgf-mc triaxial` on an unreachable e0: exit code 1 and a message naming e0 and the e reached.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/unreachable_e0.yaml
     "schema: 1\ncampaign: {name: unreachable}\nmaterial: {file: ottawa_f65}\n"
     "sample: {cov: [0], realizations: 1, particles: 300}\nconsolidation: {e0: 0.45}\ntest: {csa_percent: [0.2]}\n")
add_test(NAME test_mc_triaxial_unreachable_e0
         COMMAND sh -c "$<TARGET_FILE:sgf-mc> triaxial ${CMAKE_CURRENT_BINARY_DIR}/unreachable_e0.yaml; echo rc=$?")
set_tests_properties(test_mc_triaxial_unreachable_e0 PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "e0 = 0.45 is out of reach: e = 0\\.[0-9]+ at zero friction.*rc=1")

# The same bits whichever libm variant glibc picks for the CPU (core/PortableMath.h): a sample and the
# bench, with and without glibc's FMA and AVX2 variants masked. Skipped where the mask changes nothing.
add_executable(libm_probe libm_probe.cc)
target_link_libraries(libm_probe PRIVATE sgf_options)
add_test(NAME test_mc_same_bits_with_every_libm_variant
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/libm_variants_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:libm_probe>)
set_tests_properties(test_mc_same_bits_with_every_libm_variant PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 300)

# The README's main job end to end on the real DEM (about 3 minutes on 2 cores).
add_test(NAME test_example_quick_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_quick_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_example_quick_end_to_end PROPERTIES LABELS regression TIMEOUT 1200 PROCESSORS 2
                     ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# Morris and calibrate campaigns through sgf-mc-fake under mpiexec -n 2.
add_executable(test_mc_points test_points.cc)
target_link_libraries(test_mc_points PRIVATE sgf_mc_fake GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_points sgf-mc-fake)
gtest_discover_tests(test_mc_points PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# A stress-controlled campaign (fake tasks) through every reader of N_U: store, stopping rule, analysis,
# Morris, calibration and convergence all read criterion (a′).
add_executable(test_mc_stress_control_nu test_stress_control_nu.cc)
target_link_libraries(test_mc_stress_control_nu PRIVATE sgf_mc_fake GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_stress_control_nu sgf-mc-fake)
gtest_discover_tests(test_mc_stress_control_nu PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# sample.target_standard_error: the rule, and the farm stopping levels at 1 and 3 ranks.
add_executable(test_mc_stopping test_stopping.cc)
target_link_libraries(test_mc_stopping PRIVATE sgf_mc_fake GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_stopping sgf-mc-fake)
gtest_discover_tests(test_mc_stopping PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# Partitioned samples: 1 rank x 2 threads and 2 ranks x 1 thread write the same store (partitioned samples).
add_test(NAME test_mc_threads_farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/threads_farm_test.sh $<TARGET_FILE:sgf-mc> ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_mc_threads_farm PROPERTIES LABELS mpi SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2
                     ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# Every example campaign stays valid.
add_test(NAME test_examples_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_check_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_examples_check PROPERTIES LABELS unit TIMEOUT 120)

# calibration-small from Table 1 on the real DEM moves towards the calibrated law (about 3-5 min on 2 cores).
add_test(NAME test_calibration_small_moves_to_the_calibrated_law
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibration_small_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_calibration_small_moves_to_the_calibrated_law PROPERTIES LABELS regression TIMEOUT 1500
                     PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# The regression tier: a cyclic test on the shipped packing tests/data/packing-500.txt against
# reference q_max per cycle and N_U, within the tolerance stated in the test (a few seconds).
sgf_unit_test(test_mc_regression_packing SOURCES test_regression_packing.cc LIBS sgf_mc LABELS regression)
target_compile_definitions(test_mc_regression_packing PRIVATE SGF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Your own samples through the farm: two packing files (sgf and LAMMPS) on 2 ranks, before/after in the store.
add_test(NAME test_mc_packing_farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packing_farm_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_mc_packing_farm PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
                     ENVIRONMENT "${SGF_MC_ROOT_ENV}")

# The logger's rule on the bytes of stderr, alone and on 2 ranks (rank 0 speaks; others only warn and fail).
add_executable(test_mc_log test_log.cc)
target_link_libraries(test_mc_log PRIVATE sgf_mc GTest::gtest)
add_test(NAME test_mc_log COMMAND test_mc_log)
add_test(NAME test_mc_log_mpi_2 COMMAND ${MPIEXEC_EXECUTABLE} -n 2 --oversubscribe $<TARGET_FILE:test_mc_log>)
set_tests_properties(test_mc_log PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT "${SGF_MC_ROOT_ENV}")
set_tests_properties(test_mc_log_mpi_2 PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 120
                     ENVIRONMENT "${SGF_MC_ROOT_ENV};SGF_LOG_TEST_RANKS=2")

# --quiet and --verbose through sgf-mc and sgf-mc-fake.
add_executable(test_mc_log_levels test_log_levels.cc)
target_link_libraries(test_mc_log_levels PRIVATE sgf_mc_fake sgf_hdf5 GTest::gtest GTest::gtest_main)
add_dependencies(test_mc_log_levels sgf-mc sgf-mc-fake)
gtest_discover_tests(test_mc_log_levels PROPERTIES LABELS mpi PROCESSORS 2 ENVIRONMENT "${SGF_MC_ROOT_ENV}"
                     DISCOVERY_TIMEOUT 30)

# The seismic study on the farm: 1 and 2 ranks write the same files (about 20 s on 2 cores).
add_test(NAME test_mc_seismic_farm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/seismic_farm_test.sh $<TARGET_FILE:sgf-mc> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_mc_seismic_farm PROPERTIES LABELS mpi TIMEOUT 300 PROCESSORS 2
                     ENVIRONMENT "${SGF_MC_ROOT_ENV}")
