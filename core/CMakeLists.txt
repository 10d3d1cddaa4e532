# core: the DEM engine. Eigen and GSL, METIS and OpenMP for large scenes; never MPI, HDF5 or YAML, so the engine
# stays testable and reusable without them (README.md, "Folders").
add_library(sgf_core STATIC
  Consolidation.cc
  ContactList.cc
  CyclicTriaxialTest.cc
  Engine.cc
  IsotropicCompression.cc
  Partition.cc
  PeriodicCell.cc
  PortableMath.cc
  RandomPacking.cc
  RealizationResult.cc
  RecordSchema.cc
  RandomStream.cc
  TestOutcome.cc
)
target_include_directories(sgf_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_core PUBLIC sgf_options Eigen3::Eigen GSL::gsl PRIVATE METIS::METIS OpenMP::OpenMP_CXX)

# Sample generation (core/README.md §1).
target_sources(sgf_core PRIVATE ParticleSizeDistribution.cc SampleGenerator.cc)
