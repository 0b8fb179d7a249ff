# Benchmarks: each reports ratios against a peer run in the same process.
add_executable(drift_astar_bench astar_bench.cpp ratio_reporter.cpp)
target_link_libraries(drift_astar_bench PRIVATE drift_test_support benchmark::benchmark)
target_include_directories(drift_astar_bench SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})

add_executable(drift_smooth_bench smooth_bench.cpp ratio_reporter.cpp)
target_link_libraries(drift_smooth_bench PRIVATE drift_test_support benchmark::benchmark)

add_executable(drift_dwa_bench dwa_bench.cpp)
target_link_libraries(drift_dwa_bench PRIVATE drift_test_support benchmark::benchmark)

add_executable(drift_import_bench import_bench.cpp pcl_reader.cpp ratio_reporter.cpp)
target_link_libraries(drift_import_bench PRIVATE drift_test_support benchmark::benchmark ${PCL_LIBRARIES})
target_include_directories(drift_import_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(drift_import_bench PRIVATE ${PCL_DEFINITIONS})

# The free space of an import against the generator's truth (bench/import_level.sh).
add_executable(drift_free_iou free_iou.cpp)
target_link_libraries(drift_free_iou PRIVATE drift_test_support)

add_executable(drift_graph_bench graph_bench.cpp ratio_reporter.cpp)
target_link_libraries(drift_graph_bench PRIVATE drift_test_support benchmark::benchmark opencv_ximgproc)
target_include_directories(drift_graph_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# A load client for a running `drift serve` (REST latency and overhead, WebSocket frame timing).
add_executable(drift_load load_client.cpp)
target_link_libraries(drift_load PRIVATE drift_test_client)
target_include_directories(drift_load SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_include_directories(drift_load PRIVATE ${PROJECT_SOURCE_DIR})

# The soak client: planners, simulators and uploaders at once for a set time (bench/soak.sh).
add_executable(drift_soak soak_client.cpp)
target_link_libraries(drift_soak PRIVATE drift_test_client)
add_dependencies(drift_test_programs drift_soak)  # the test command's soak
