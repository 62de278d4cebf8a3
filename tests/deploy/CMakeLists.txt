# The deployment files as their tools read them: the systemd units (systemd-analyze verify) and the example
# boat configuration (tests/onboard reads it). Suites are named deploy_*.
add_test(NAME deploy_systemd_units_verify
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/verify_units.sh" "${PROJECT_SOURCE_DIR}/deploy/systemd" "${PROJECT_BINARY_DIR}/bin"
          "${CMAKE_CURRENT_BINARY_DIR}/units")
set_tests_properties(deploy_systemd_units_verify PROPERTIES PASS_REGULAR_EXPRESSION
  "verified: rivermap-client@boat-1.service rivermap-console.service rivermap-server.service" TIMEOUT 60)
