# mc: the farm and the sgf-mc command line.
add_custom_target(sgf_build_info ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -DVERSION=${PROJECT_VERSION} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/BuildInfo.h.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/BuildInfo.h -P ${CMAKE_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/BuildInfo.h
  COMMENT "git revision into BuildInfo.h")

add_library(sgf_mc STATIC
  BuildInfo.cc
  Log.cc
  verb_bench.cc
  verb_check.cc
  verb_run.cc
)
target_include_directories(sgf_mc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(sgf_mc sgf_build_info)
target_link_libraries(sgf_mc PUBLIC sgf_io sgf_analysis sgf_core MPI::MPI_CXX CLI11::CLI11
                      nlohmann_json::nlohmann_json fmt::fmt PRIVATE sgf_hdf5 METIS::METIS spdlog::spdlog)

add_executable(sgf-mc main.cc)
target_link_libraries(sgf-mc PRIVATE sgf_mc)
set_target_properties(sgf-mc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_sources(sgf_mc PRIVATE RealizationTask.cc verb_triaxial.cc)
# The farm: plan, the MPI master/worker loop (DEM campaigns and the seismic study), the seam for
# test-only faults, the interrupt and parent watch, progress, the status verb.
target_sources(sgf_mc PRIVATE TaskList.cc TaskFarm.cc Farm.cc FaultInjection.cc Interrupt.cc Progress.cc verb_status.cc)
# The analysis stage's command line (analysis/README.md).
target_sources(sgf_mc PRIVATE verb_analyze.cc)
# Parameter-point campaigns (Morris, calibrate): the calibration driver; Morris runs through the plan alone.
target_sources(sgf_mc PRIVATE Calibration.cc)
# What each campaign type does once read: its task list, its run, its analysis (io/Campaign.cc reads it).
target_sources(sgf_mc PRIVATE CampaignTypes.cc)
# The seismic monopile application (analysis/seismic/README.md).
target_sources(sgf_mc PRIVATE verb_seismic.cc)
target_link_libraries(sgf_mc PUBLIC sgf_seismic)
