# Suites are named nmea_* so that `ctest -R nmea` selects them (CTest matches case-sensitively).
rivermap_gtest(test_nmea
  SOURCES nmea_sentence_test.cpp nmea_decode_test.cpp nmea_log_test.cpp nmea_writer_test.cpp
          nmea_real_logs_test.cpp nmea_receiver_quirks_test.cpp receiver_stream_splitter_test.cpp
  DEPS rivermap::nmea nlohmann_json::nlohmann_json)

# The command line: a real log decodes (header and summary), a missing file fails with a message naming it.
set(_rtk_log "${RIVERMAP_REAL_DATA_DIR}/gnss/nmea-rtk.log")
add_test(NAME nmea_cli_real_log COMMAND $<TARGET_FILE:rivermap-nmea> "${_rtk_log}")
set_tests_properties(nmea_cli_real_log PROPERTIES PASS_REGULAR_EXPRESSION
  "stamp_s,time_of_day_s,lat_deg,lon_deg,alt_msl_m.*1584538099\\.600,48499\\.600,41\\.574965910,-93\\.750571901,278\\.1610.*122 fixes \\(dgps 104, rtk_fixed 18\\)")

add_test(NAME nmea_cli_output_file
  COMMAND $<TARGET_FILE:rivermap-nmea> "${_rtk_log}" -o "${CMAKE_CURRENT_BINARY_DIR}/nmea-rtk.csv")
add_test(NAME nmea_cli_output_file_content
  COMMAND ${CMAKE_COMMAND} -DFILE=${CMAKE_CURRENT_BINARY_DIR}/nmea-rtk.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/cat_file.cmake)
set_tests_properties(nmea_cli_output_file PROPERTIES FIXTURES_SETUP nmea_csv)
set_tests_properties(nmea_cli_output_file_content PROPERTIES FIXTURES_REQUIRED nmea_csv
  PASS_REGULAR_EXPRESSION "stamp_s,time_of_day_s.*rtk_fixed,19,0\\.70")

add_test(NAME nmea_cli_help COMMAND $<TARGET_FILE:rivermap-nmea> --help)
set_tests_properties(nmea_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "GGA, GNS, RMC.*-o,--output")

add_test(NAME nmea_cli_missing_file COMMAND $<TARGET_FILE:rivermap-nmea> /nonexistent/missing.nmea)
set_tests_properties(nmea_cli_missing_file PROPERTIES WILL_FAIL TRUE)
add_test(NAME nmea_cli_missing_file_message COMMAND $<TARGET_FILE:rivermap-nmea> /nonexistent/missing.nmea)
set_tests_properties(nmea_cli_missing_file_message PROPERTIES
  PASS_REGULAR_EXPRESSION "error: /nonexistent/missing\\.nmea: cannot open")
