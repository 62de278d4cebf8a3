# DDS types (docs/dds-topics.md): idlc generates C sources once; they are compiled (as C) into one static library.
idlc_generate(TARGET rivermap_idl_generated
  FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/rivermap/common.idl"
    "${CMAKE_CURRENT_SOURCE_DIR}/rivermap/relocalization.idl"
    "${CMAKE_CURRENT_SOURCE_DIR}/rivermap/tiles.idl"
    "${CMAKE_CURRENT_SOURCE_DIR}/rivermap/status.idl"
    "${CMAKE_CURRENT_SOURCE_DIR}/rivermap/map_changes.idl"
  BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}"
  INCLUDES "${CMAKE_CURRENT_SOURCE_DIR}"
  WARNINGS no-implicit-extensibility)

add_library(rivermap_idl STATIC)
add_library(rivermap::idl ALIAS rivermap_idl)
# PRIVATE: the generated sources are compiled here only, not again in every consumer.
target_link_libraries(rivermap_idl PRIVATE rivermap_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(rivermap_idl PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
set_target_properties(rivermap_idl PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
