# analysis/signals: signal processing for the seismic application (analysis/seismic/README.md): rainflow counting
# (offline and online), damage equivalent loads, ground-motion records (PEER .AT2 reader, synthetic
# Kanai–Tajimi / Clough–Penzien records), linear 1D site response. GSL, Eigen and core's Error only.
add_library(sgf_signals STATIC
  AccelerationRecord.cc
  At2Reader.cc
  DamageEquivalentLoad.cc
  Rainflow.cc
  RealFft.cc
  SiteResponse.cc
  SyntheticGroundMotion.cc
)
target_include_directories(sgf_signals PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_signals PUBLIC sgf_options sgf_core GSL::gsl Eigen3::Eigen)
