# rivermap-fleet: the server and N simulated boats on loopback in one command (recorded or through the live
# path), scored per section kind.
rivermap_program(rivermap-fleet SOURCES main.cpp fleet_boat.cpp fleet_report.cpp notify_listener.cpp topic_recorder.cpp
  DEPS rivermap::dds rivermap::dataset rivermap::eval rivermap::io CLI11::CLI11)
target_compile_definitions(rivermap-fleet PRIVATE RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
