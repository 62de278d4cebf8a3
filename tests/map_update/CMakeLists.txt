rivermap_gtest(test_map_update SOURCES change_evidence_test.cpp change_monitor_test.cpp
  DEPS rivermap::map_update rivermap::io nlohmann_json::nlohmann_json)
