# Shore server: map building, tile store, relocalizer, DDS service, console. One folder per library; programs in
# tools/ (after console/, whose page target rivermap-console depends on).
add_subdirectory(mapping)
add_subdirectory(console)
add_subdirectory(tools)
add_subdirectory(map_store)
add_subdirectory(relocalization)
add_subdirectory(map_update)
add_subdirectory(service)
