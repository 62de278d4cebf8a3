# Maps kept current by the fleet (issue 18, point 4): the change evidence of the boats' verified scans, the
# server's background monitor of it, and the change list it writes.
rivermap_library(map_update
  SOURCES change_evidence.cpp change_evidence_file.cpp map_free_space.cpp change_monitor.cpp change_list_json.cpp
  PUBLIC_DEPS rivermap::map rivermap::core Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS rivermap::map_store rivermap::io rivermap::octomap nlohmann_json::nlohmann_json)
