# The shore service over DDS: relocalization requests through a worker pool, differential tile transfer,
# catalog, fleet and health publishing (docs/service.md).
rivermap_library(service
  SOURCES tile_transfer.cpp boat_writers.cpp sender_partition.cpp upload_throttle.cpp tile_prefetcher.cpp service_region.cpp map_change_message.cpp shore_server.cpp
  PUBLIC_DEPS rivermap::map_store rivermap::relocalization rivermap::map_update rivermap::dds rivermap::map Threads::Threads
  PRIVATE_DEPS rivermap::geo rivermap::io nlohmann_json::nlohmann_json)
