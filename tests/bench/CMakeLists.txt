# Benchmarks: programs that print a table with a baseline; never timed unit tests. Run them by hand, e.g.
#   build/bin/bench_sim
rivermap_program(bench_sim SOURCES bench_sim.cpp DEPS rivermap::sim CLI11::CLI11)
# A smoke run keeps the benchmark building and working (its exit code checks BVH == brute force hits).
add_test(NAME bench_sim_smoke COMMAND bench_sim --scenario tiny --frames 2 --baseline-rays 2000)

# Velodyne decoding: rivermap (in memory, from pcap) against the VLP-16 packet rate and PCL's VLPGrabber.
rivermap_program(bench_velodyne SOURCES bench_velodyne.cpp DEPS rivermap::velodyne rivermap::pcl PkgConfig::PCAP CLI11::CLI11)
target_compile_definitions(bench_velodyne PRIVATE RIVERMAP_REAL_DATA_DIR="${RIVERMAP_REAL_DATA_DIR}")
add_test(NAME velodyne_bench_smoke COMMAND bench_velodyne --packets 2000 --runs 1)

# Odometry: rivermap's LidarOdometry against PCL's IterativeClosestPoint on the same preloaded sweeps, e.g.
#   build/bin/bench_odometry --pass out/demo/survey --frames 600 --metric point-to-plane   (the product's metric)
rivermap_program(bench_odometry SOURCES bench_odometry.cpp
  DEPS rivermap::odometry rivermap::dataset rivermap::pcl CLI11::CLI11)
# Smoke run on 5 s of the tiny survey it generates itself (~1 s), so the benchmark keeps building and working.
add_test(NAME odometry_bench_tiny_data
  COMMAND rivermap-sim --scenario tiny --pass survey --duration 5 -o "${CMAKE_CURRENT_BINARY_DIR}/bench_tiny")
set_tests_properties(odometry_bench_tiny_data PROPERTIES FIXTURES_SETUP odometry_bench_tiny)
add_test(NAME odometry_bench_smoke
  COMMAND bench_odometry --pass "${CMAKE_CURRENT_BINARY_DIR}/bench_tiny/survey" --frames 40)
set_tests_properties(odometry_bench_smoke PROPERTIES FIXTURES_REQUIRED odometry_bench_tiny
  PASS_REGULAR_EXPRESSION "PCL IterativeClosestPoint")

# Relocalization: navigation scans against the survey map from 2 m / 10 deg and 10 m / 30 deg priors, rivermap
# against PCL's NDT and ICP on the same scans, map and priors, e.g.
#   build/bin/bench_relocalization --navigation out/demo/navigation --map out/demo/map_gt
rivermap_program(bench_relocalization SOURCES bench_relocalization.cpp
  DEPS rivermap::relocalization rivermap::odometry rivermap::dataset rivermap::pcl CLI11::CLI11)

# The shore server under load: 1, 10 and 50 boats over loopback DDS against rivermap-server, e.g.
#   build/bin/bench_service --map out/demo/map_gt --pass out/demo/navigation
rivermap_program(bench_service SOURCES bench_service.cpp DEPS rivermap::dds rivermap::dataset CLI11::CLI11)
target_compile_definitions(bench_service PRIVATE RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(bench_service rivermap-server)

# The live path at sensor rate against the recorded-pass source on the same pass (latency, CPU per sweep,
# dropped sweeps), and its resident memory over 36,000 sweeps (an hour: run by hand), e.g.
#   build/bin/bench_live --pass build/tests/onboard/tiny_capture/survey
rivermap_program(bench_live SOURCES bench_live.cpp DEPS rivermap::onboard CLI11::CLI11)
target_compile_definitions(bench_live PRIVATE RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
add_dependencies(bench_live rivermap-replay)
# Smoke run on 3 s of the tiny capture (tests/onboard makes it), so the benchmark keeps building and working.
add_test(NAME onboard_bench_live_smoke
  COMMAND bench_live --pass "${PROJECT_BINARY_DIR}/tests/onboard/tiny_capture/survey" --seconds 3 --skip-memory --port-offset 420)
set_tests_properties(onboard_bench_live_smoke PROPERTIES FIXTURES_REQUIRED onboard_tiny RUN_SERIAL TRUE TIMEOUT 120
  PASS_REGULAR_EXPRESSION "ratio live/recorded")

# The offline adjustments: the least squares over a pass against the paper's offline trajectory, e.g.
#   build/bin/bench_adjustment --pass out/figures/canal-easy-w2/survey --odometry out/figures/canal-easy-w2/odom.tum \
#       --log out/figures/canal-easy-w2/odometry.tum.csv
rivermap_program(bench_adjustment SOURCES bench_adjustment.cpp DEPS rivermap::pipeline CLI11::CLI11)
add_test(NAME positioning_bench_adjustment_smoke COMMAND bench_adjustment --runs 1)
set_tests_properties(positioning_bench_adjustment_smoke PROPERTIES PASS_REGULAR_EXPRESSION "with the matches' covariance")

# The console under 50 boats' telemetry (poses 10 Hz, status 1 Hz): sample-to-WebSocket delay against a plain
# DDS reader in its own process, the console's CPU, the page's frame time in Chromium, e.g.
#   build/bin/bench_console --boats 50
find_package(Boost 1.74 REQUIRED)
rivermap_program(bench_console SOURCES bench_console.cpp DEPS rivermap::dds Boost::headers nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(bench_console PRIVATE RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_console rivermap-console)
add_test(NAME console_bench_smoke COMMAND bench_console --boats 5 --seconds 3 --warmup 1 --no-browser)
set_tests_properties(console_bench_smoke PROPERTIES PASS_REGULAR_EXPRESSION "rivermap-console WebSocket" TIMEOUT 120)

# The fine stage's nearest-point search over a map's tiles (whole voxels or octants, shuffled against
# Z-ordered queries) against PCL's KdTreeFLANN on the same points, e.g.
#   build/bin/bench_tile_index --map out/demo/map --navigation out/demo/navigation
rivermap_program(bench_tile_index SOURCES bench_tile_index.cpp
  DEPS rivermap::relocalization rivermap::odometry rivermap::dataset rivermap::pcl CLI11::CLI11)
