# analysis/seismic: the monopile wind turbine on degrading p-y springs (analysis/seismic/README.md):
# beam model, p-y springs, Newmark–Newton time histories with online rainflow degradation, ensemble
# statistics and plots. Signals (records, site response, rainflow, DEL) come from analysis/signals.
add_library(sgf_seismic STATIC
  BandedMatrix.cc
  BeamModel.cc
  GroundMotion.cc
  MonopileModel.cc
  PySpring.cc
  SeismicSimulation.cc
  SeismicStudy.cc
)
target_include_directories(sgf_seismic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_seismic PUBLIC sgf_signals sgf_analysis sgf_io sgf_core sgf_options Eigen3::Eigen GSL::gsl)

# Built-in turbines (`turbine: {file: iea15mw_monopile}`): found in the source tree, or, when the binary
# has moved away from it, in turbines/ beside the binary.
target_compile_definitions(sgf_seismic PRIVATE SGF_TURBINES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/turbines")
file(GLOB SGF_TURBINE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/turbines/*.yaml)
foreach(turbine ${SGF_TURBINE_FILES})
  get_filename_component(name ${turbine} NAME)
  configure_file(${turbine} ${CMAKE_BINARY_DIR}/turbines/${name} COPYONLY)
endforeach()
