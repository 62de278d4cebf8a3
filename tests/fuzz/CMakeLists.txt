# libFuzzer harnesses, one per parser or decoder that faces outside data (docs/fuzzing.md). Built only in the
# fuzz tree (RIVERMAP_FUZZ=ON, clang, ASan + UBSan). Each one's seed corpus is in corpus/<name>/; CTest replays it
# (-runs=0: every input once, no mutation) with the limits of a fuzz run: 1 s per input, 2 GiB of memory.
function(rivermap_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  rivermap_target_defaults(fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  add_dependencies(rivermap_fuzzers fuzz_${name})
  add_test(NAME fuzz_${name}_corpus
    COMMAND fuzz_${name} -runs=0 -timeout=1 -rss_limit_mb=2048 "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set_tests_properties(fuzz_${name}_corpus PROPERTIES TIMEOUT 300)
endfunction()

add_custom_target(rivermap_fuzzers)
rivermap_fuzzer(nmea DEPS rivermap::nmea)
rivermap_fuzzer(pcd DEPS rivermap::io)
rivermap_fuzzer(pcap DEPS rivermap::velodyne)
rivermap_fuzzer(velodyne_packets DEPS rivermap::velodyne)
rivermap_fuzzer(velodyne_calibration DEPS rivermap::velodyne)
rivermap_fuzzer(text_files DEPS rivermap::io rivermap::dataset rivermap::map)
rivermap_fuzzer(upload DEPS rivermap::dds)
rivermap_fuzzer(tile_chunks DEPS rivermap::link)
rivermap_fuzzer(tile_search DEPS rivermap::map_store rivermap::io)
rivermap_fuzzer(change_evidence DEPS rivermap::map_update)
