# Finds every dependency with CMake's own modules (METIS with ours) and stops with a one-line
# reason naming the Debian package when one is missing. `bash cmake/install-deps.sh` installs them all.

function(sgf_missing what package)
  message(FATAL_ERROR "sgf-mc: ${what} not found: install the Debian package '${package}' "
                      "(or run: bash cmake/install-deps.sh)")
endfunction()

find_package(MPI QUIET COMPONENTS C CXX)
if(NOT MPI_FOUND)
  sgf_missing("MPI (Open MPI)" "libopenmpi-dev")
endif()

# Debian ships a serial and a parallel HDF5; the store needs the MPI-IO driver.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 QUIET COMPONENTS C)
if(NOT HDF5_FOUND)
  sgf_missing("HDF5" "libhdf5-openmpi-dev")
endif()
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "sgf-mc: the HDF5 found (${HDF5_INCLUDE_DIRS}) is the serial build; the store needs the "
                      "parallel one: install 'libhdf5-openmpi-dev' and reconfigure in a fresh build directory")
endif()
add_library(sgf_hdf5 INTERFACE)
target_include_directories(sgf_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(sgf_hdf5 INTERFACE ${HDF5_LIBRARIES} MPI::MPI_C)
# The C API only: Open MPI's deprecated C++ bindings would otherwise need libmpi_cxx in every link.
target_compile_definitions(sgf_hdf5 INTERFACE ${HDF5_DEFINITIONS} OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT Eigen3_FOUND)
  sgf_missing("Eigen3" "libeigen3-dev")
endif()

find_package(GSL QUIET)
if(NOT GSL_FOUND)
  sgf_missing("GSL" "libgsl-dev")
endif()

find_package(METIS QUIET)
if(NOT METIS_FOUND)
  sgf_missing("METIS" "libmetis-dev")
endif()

# The threaded pair loop of large scenes (core/README.md §3); GCC's libgomp.
find_package(OpenMP QUIET COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
  sgf_missing("OpenMP for C++" "libgomp1 (with g++)")
endif()

find_package(yaml-cpp QUIET)
if(NOT yaml-cpp_FOUND)
  sgf_missing("yaml-cpp" "libyaml-cpp-dev")
endif()

find_package(CLI11 QUIET)
if(NOT CLI11_FOUND)
  sgf_missing("CLI11" "libcli11-dev")
endif()

find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  sgf_missing("nlohmann-json" "nlohmann-json3-dev")
endif()

# Messages on stderr (mc/Log.h) and number formatting. Debian's spdlog is built on the system fmt.
find_package(fmt QUIET CONFIG)
if(NOT fmt_FOUND)
  sgf_missing("fmt" "libfmt-dev")
endif()
find_package(spdlog QUIET CONFIG)
if(NOT spdlog_FOUND)
  sgf_missing("spdlog" "libspdlog-dev")
endif()

if(SGF_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    sgf_missing("GoogleTest" "libgtest-dev")
  endif()
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    sgf_missing("Google Benchmark" "libbenchmark-dev")
  endif()
endif()
