# Tests mirror the source tree. Labels: unit, mpi, regression, stability, fuzz, bench, slurm (see README "Tests").
include(GoogleTest)
# tests/TestSupport.h for every test folder.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

function(sgf_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 30)
endfunction()

add_subdirectory(core)
add_subdirectory(analysis)
add_subdirectory(bench)
add_subdirectory(io)
add_subdirectory(mc)
