rivermap_gtest(test_map_update SOURCES change_evidence_test.cpp change_monitor_test.cpp map_change_writer_test.cpp
  DEPS rivermap::map_update rivermap::map_store rivermap::mapping rivermap::io rivermap::octomap nlohmann_json::nlohmann_json)
