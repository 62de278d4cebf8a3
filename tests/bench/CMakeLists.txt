# Benchmarks: programs that print a table with a baseline; never timed unit tests. Run them by hand, e.g.
#   build/bin/bench_sim
rivermap_program(bench_sim SOURCES bench_sim.cpp DEPS rivermap::sim CLI11::CLI11)
# A smoke run keeps the benchmark building and working (its exit code checks BVH == brute force hits).
add_test(NAME bench_sim_smoke COMMAND bench_sim --scenario tiny --frames 2 --baseline-rays 2000)

# Velodyne decoding: rivermap (in memory, from pcap) against the VLP-16 packet rate and PCL's VLPGrabber.
rivermap_program(bench_velodyne SOURCES bench_velodyne.cpp DEPS rivermap::sensors rivermap::pcl PkgConfig::PCAP CLI11::CLI11)
target_compile_definitions(bench_velodyne PRIVATE RIVERMAP_REAL_DATA_DIR="${RIVERMAP_REAL_DATA_DIR}")
add_test(NAME sensors_bench_velodyne_smoke COMMAND bench_velodyne --packets 2000 --runs 1)
