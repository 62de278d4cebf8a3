# Maps kept current by the fleet (issue 18, point 4): the change evidence of the boats' verified scans, the
# server's background monitor of it, the change list it writes, and the map's next version with the changes.
rivermap_library(map_update
  SOURCES change_evidence.cpp change_evidence_file.cpp map_free_space.cpp change_monitor.cpp change_list_json.cpp
          map_change_writer.cpp
  PUBLIC_DEPS rivermap::map rivermap::map_store rivermap::core Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS rivermap::io rivermap::octomap nlohmann_json::nlohmann_json)
