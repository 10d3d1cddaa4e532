# io: campaign YAML -> validated specs, the HDF5 store, packing files, engine checkpoints.
add_library(sgf_io STATIC
  Campaign.cc
  PackingText.cc
)
target_include_directories(sgf_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_io PUBLIC sgf_core PRIVATE yaml-cpp sgf_hdf5)
