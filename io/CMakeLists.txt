# io: campaign YAML -> validated specs, the HDF5 store, packing files, engine checkpoints.
add_library(sgf_io STATIC
  Campaign.cc
  CostEstimate.cc
  CampaignStoreCheck.cc
  NumberText.cc
  PackingText.cc
  SeismicConfig.cc
  YamlSchema.cc
  YamlTree.cc
)
target_include_directories(sgf_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sgf_io PUBLIC sgf_core PRIVATE yaml-cpp sgf_hdf5 nlohmann_json::nlohmann_json fmt::fmt)

# Built-in materials (`material: {file: ottawa_f65}`): found in the source tree, or, when the binary
# has moved away from it, in materials/ beside the binary.
target_compile_definitions(sgf_io PRIVATE SGF_MATERIALS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/materials")
file(GLOB SGF_MATERIAL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/materials/*.yaml)
foreach(material ${SGF_MATERIAL_FILES})
  get_filename_component(name ${material} NAME)
  configure_file(${material} ${CMAKE_BINARY_DIR}/materials/${name} COPYONLY)
endforeach()
# Built-in contact laws (`contact: {file: ottawa_f65_leap}`), the same way.
file(GLOB SGF_LAW_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/materials/laws/*.yaml)
foreach(law ${SGF_LAW_FILES})
  get_filename_component(name ${law} NAME)
  configure_file(${law} ${CMAKE_BINARY_DIR}/materials/laws/${name} COPYONLY)
endforeach()

# ParaView export of samples.
target_sources(sgf_io PRIVATE VtkExport.cc)

# The campaign store (HDF5, parallel) and task checkpoints; zlib for the store's CRC-32 checksums.
target_sources(sgf_io PRIVATE Hdf5.cc Store.cc Checkpoint.cc)
find_package(ZLIB REQUIRED)
target_link_libraries(sgf_io PRIVATE ZLIB::ZLIB)

# Tables of the analysis stage, and the store's /analysis group.
target_sources(sgf_io PRIVATE ResultTable.cc AnalysisStore.cc)
