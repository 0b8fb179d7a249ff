# libFuzzer targets, one per parser of outside input (clang, ASan + UBSan): scripts/fuzz.sh.
# They link the server's library as the tests do, so no source is compiled twice; the code
# they feed carries the fuzzer's coverage instrumentation (drift_fuzz_coverage).
add_library(drift_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(drift_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drift_fuzz_support PUBLIC drift_server)
drift_fuzz_coverage(drift_fuzz_support)

foreach(target ros_map movingai cloud_import rest_json ws_command http_target)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE drift_fuzz_support)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  drift_fuzz_coverage(fuzz_${target})
  add_dependencies(drift_test_programs fuzz_${target})
endforeach()
