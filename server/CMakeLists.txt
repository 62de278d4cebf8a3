# Shore server: map building, tile store, relocalizer, DDS service. One folder per library; programs in tools/.
add_subdirectory(mapping)
add_subdirectory(tools)
add_subdirectory(map_store)
add_subdirectory(relocalization)
add_subdirectory(service)
