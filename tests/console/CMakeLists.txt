# The shore console: its fleet view, alerts, token check and top views (console_view_test), its HTTP API,
# WebSocket and read-only participant against a running rivermap-console on loopback DDS (console_api_test),
# and the page in a real browser while the tiny fleet sails (console_browser).
find_package(Boost 1.74 REQUIRED)
rivermap_gtest(test_console SOURCES console_view_test.cpp console_api_test.cpp
  DEPS rivermap::console rivermap::service rivermap::dds rivermap::io Boost::headers PkgConfig::CAIRO)
add_dependencies(test_console rivermap-console)

# Playwright (the page's npm devDependency) drives Debian's Chromium against the console that rivermap-fleet
# starts beside the server and three tiny boats at sensor rate for 45 s; the server is killed 15 s in and back 6 s later.
# The server watches the map for changes (--map-changes): the page lists what its monitor voted.
find_program(RIVERMAP_NODE node)
if(RIVERMAP_NODE)
  set(_tiny "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny")
  add_test(NAME console_browser_tiny_fleet
    COMMAND "${RIVERMAP_NODE}" "${CMAKE_CURRENT_SOURCE_DIR}/console_browser_test.mjs" "${PROJECT_SOURCE_DIR}/server/console/web"
            "${CMAKE_CURRENT_BINARY_DIR}/browser" "${PROJECT_BINARY_DIR}/bin/rivermap-fleet"
            --map "${PROJECT_BINARY_DIR}/tests/service/tiny_map_gt" --rate 1 --every 50 --console 0
            --frames 450 --restart-server-after 15 --server-down 6 --map-changes "${CMAKE_CURRENT_BINARY_DIR}/browser/map-changes.json"
            --boat "boat-1=${_tiny}/navigation" --boat "boat-2=${_tiny}/navigation@300" --boat "boat-3=${_tiny}/survey")
  set_tests_properties(console_browser_tiny_fleet PROPERTIES FIXTURES_REQUIRED service_tiny_map_gt TIMEOUT 300 RUN_SERIAL TRUE
    ATTACHED_FILES "${CMAKE_CURRENT_BINARY_DIR}/browser/console.png")
endif()
