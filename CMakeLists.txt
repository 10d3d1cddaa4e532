cmake_minimum_required(VERSION 3.25)
project(sgf-mc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Monte Carlo DEM cyclic triaxial tests for random soil fatigue parameters")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SGF_BUILD_TESTS "Build the test suite and benchmarks" ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CompilerOptions)
include(Dependencies)
include(GitRevision)

# Dependency direction (README.md, "Folders"): core <- io <- mc, analysis reads the store through io.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(mc)

if(SGF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
