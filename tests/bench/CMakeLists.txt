# Benchmarks: programs that print a table with a baseline; never timed unit tests. Run them by hand, e.g.
#   build/bin/bench_sim
rivermap_program(bench_sim SOURCES bench_sim.cpp DEPS rivermap::sim CLI11::CLI11)
# A smoke run keeps the benchmark building and working (its exit code checks BVH == brute force hits).
add_test(NAME bench_sim_smoke COMMAND bench_sim --scenario tiny --frames 2 --baseline-rays 2000)
