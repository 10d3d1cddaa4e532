# analysis: statistics, fits, fatigue models, tables and plots; reads the store through io, calls no MPI.
add_library(sgf_analysis STATIC
  CampaignSummary.cc
  DegradationFit.cc
  DegradationModel.cc
  FatigueCurve.cc
  Statistics.cc
  Normality.cc
  Histogram.cc
  Gnuplot.cc
  MorrisDesign.cc
  MorrisAnalysis.cc
  SimplexCalibration.cc
  GaussNewtonCalibration.cc
  CalibrationReport.cc
)
# `sgf-mc analyze`: a store reduced to tables, fatigue-line ensembles and the report.
target_sources(sgf_analysis PRIVATE CampaignAnalysis.cc AnalysisReport.cc MorrisCampaign.cc ConvergenceStudy.cc StoppingRule.cc)
target_include_directories(sgf_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_analysis PUBLIC sgf_io sgf_options GSL::gsl Eigen3::Eigen)

add_subdirectory(signals)
add_subdirectory(seismic)
