# Engine tests (also built with the sanitizers) and server tests.
add_library(drift_test_support STATIC
  support/ascii_map.cpp
  support/bgl_grid_astar.cpp
  support/geometry_check.cpp
  support/free_iou.cpp
  support/png_gray.cpp
)
target_link_libraries(drift_test_support PUBLIC drift_engine opencv_core PRIVATE PNG::PNG)
target_include_directories(drift_test_support SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_include_directories(drift_test_support SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_definitions(drift_test_support PUBLIC
  DRIFT_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps"
  # Outside ground truth lives beside the repository (../shared/data).
  DRIFT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# The test programs' main (GoogleTest's, with the binary's memory policy).
add_library(drift_test_main STATIC support/test_main.cpp)
target_link_libraries(drift_test_main PUBLIC GTest::gtest PRIVATE drift_engine)

# One ctest test per GoogleTest suite (tests/suite_tests.cmake), discovered after linking.
function(drift_suite_tests target label timeout)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake)
  add_custom_command(TARGET ${target} POST_BUILD BYPRODUCTS ${out}
    COMMAND ${CMAKE_COMMAND} -D EXE=$<TARGET_FILE:${target}> -D OUT=${out} -D LABELS=${label}
            -D TIMEOUT=${timeout} -D WORKDIR=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/suite_tests.cmake
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${out})
endfunction()

add_executable(drift_engine_tests
  engine/core/convex_polygon_test.cpp
  engine/core/file_io_test.cpp
  engine/core/tiled_field_test.cpp
  engine/grid/occupancy_grid_test.cpp
  engine/grid/distance_field_test.cpp
  engine/grid/roadway_width_test.cpp
  engine/grid/point_clearance_test.cpp
  engine/grid/ros_map_io_test.cpp
  engine/grid/tile_directory_test.cpp
  engine/grid/movingai_io_test.cpp
  engine/grid/roadway_generator_test.cpp
  engine/grid/roadway_graph_test.cpp
  engine/grid/map_tiles_test.cpp
  engine/robot/footprint_test.cpp
  engine/robot/footprint_checker_test.cpp
  engine/robot/heading_masks_test.cpp
  engine/robot/robot_params_test.cpp
  engine/global/heuristic_test.cpp
  engine/global/astar_test.cpp
  engine/global/astar_movingai_test.cpp
  engine/global/astar_bgl_test.cpp
  engine/global/corridor_search_test.cpp
  engine/global/landmark_heuristic_test.cpp
  engine/global/planning_map_test.cpp
  engine/nav/route_planner_test.cpp
  engine/metrics/path_metrics_test.cpp
  engine/metrics/path_shape_test.cpp
  engine/smooth/bspline_test.cpp
  engine/smooth/spline_fit_test.cpp
  engine/smooth/path_complexity_test.cpp
  engine/smooth/adaptive_smoother_test.cpp
  engine/local/obstacles_test.cpp
  engine/local/dwa_planner_test.cpp
  engine/local/safety_layer_test.cpp
  engine/local/prediction_test.cpp
  engine/agents/agent_set_test.cpp
  engine/nav/simulation_test.cpp
  engine/nav/chassis_scenarios_test.cpp
  engine/nav/recovery_test.cpp
  engine/nav/movers_test.cpp
  engine/nav/agent_scenarios_test.cpp
  engine/nav/simulation_batch_test.cpp
  engine/cloud/cloud_import_test.cpp
  engine/cloud/cloud_terrain_test.cpp
  engine/cloud/real_scan_test.cpp
  engine/cloud/cloud_stream_test.cpp
)
target_link_libraries(drift_engine_tests PRIVATE drift_test_support drift_test_main nlohmann_json::nlohmann_json opencv_imgproc)
target_include_directories(drift_engine_tests SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
drift_suite_tests(drift_engine_tests engine 1500)  # ctest's default: a suite under TSan takes minutes
add_dependencies(drift_test_programs drift_engine_tests)

# Ours held to OpenCV's: the map image codecs to imgcodecs, the skeleton to ximgproc's
# thinning. A program of their own: those two libraries bring 120 more shared libraries,
# 110 ms of dynamic loading at each start of a program that links them (README, the test
# command), which the other suites' hundred-odd starts need not pay.
add_executable(drift_peer_tests
  peers/map_image_test.cpp
  peers/free_space_skeleton_test.cpp
)
target_link_libraries(drift_peer_tests PRIVATE drift_test_support drift_test_main opencv_imgcodecs opencv_ximgproc PNG::PNG)
drift_suite_tests(drift_peer_tests peers 1500)
add_dependencies(drift_test_programs drift_peer_tests)

# `drift experiments` checked against direct engine calls (release build only: the
# sanitizer run covers the engine it calls, and `drift experiments` via the server tests).
if(NOT DRIFT_SANITIZE)
  add_executable(drift_experiments_tests experiments/experiments_test.cpp)
  target_link_libraries(drift_experiments_tests PRIVATE drift_experiments drift_test_support drift_test_main)
  # One process for the suite: its fixture runs the experiments once (30 s) for every test,
  # where a process per test would run them nine times.
  add_test(NAME ExperimentsTest COMMAND drift_experiments_tests)
  set_tests_properties(ExperimentsTest PROPERTIES LABELS experiments TIMEOUT 300 COST 13)  # started first: see slowest_first.cmake
  add_dependencies(drift_test_programs drift_experiments_tests)
endif()

# The one loopback HTTP and WebSocket client: the server tests' and bench/'s load and soak clients'.
add_library(drift_test_client STATIC support/test_client.cpp)
target_include_directories(drift_test_client PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(drift_test_client SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
target_link_libraries(drift_test_client PUBLIC nlohmann_json::nlohmann_json Threads::Threads)

add_executable(drift_server_tests
  server/cli/plan_command_test.cpp
  server/cli/generate_command_test.cpp
  server/cli/cli_args_test.cpp
  server/cli/simulate_command_test.cpp
  server/cli/import_command_test.cpp
  server/cli/experiments_command_test.cpp
  server/http/rest_api_test.cpp
  server/http/ws_session_test.cpp
  server/http/upload_test.cpp
  server/http/codec_test.cpp
  server/http/bad_input_test.cpp
  server/http/shared_store_test.cpp
  server/http/tiled_map_test.cpp
  server/foxglove/mcap_writer_test.cpp
  server/foxglove/foxglove_session_test.cpp
  server/foxglove/client_queue_test.cpp
  server/ws/sim_pacer_test.cpp
)
add_dependencies(drift_server_tests drift)
target_compile_definitions(drift_server_tests PRIVATE DRIFT_BINARY="$<TARGET_FILE:drift>")
target_link_libraries(drift_server_tests PRIVATE drift_cli drift_test_client drift_test_support drift_test_main)
drift_suite_tests(drift_server_tests server 1500)
add_dependencies(drift_test_programs drift_server_tests)

if(DRIFT_TSAN)
  target_link_libraries(drift_engine_tests PRIVATE drift_tsan_defaults)
  target_link_libraries(drift_server_tests PRIVATE drift_tsan_defaults)
  target_link_libraries(drift_peer_tests PRIVATE drift_tsan_defaults)
endif()


# The layering rule (one table in scripts/check_layers.mjs): the tree keeps it, and a tree
# that breaks each rule once (tests/layering/bad) has exactly its six breaches reported.
find_program(DRIFT_NODE node)
if(DRIFT_NODE)
  add_test(NAME Layering.TheTreeKeepsTheRule COMMAND ${DRIFT_NODE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.mjs)
  add_test(NAME Layering.EachBreachIsCaught
           COMMAND ${DRIFT_NODE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.mjs ${CMAKE_CURRENT_SOURCE_DIR}/layering/bad)
  set_tests_properties(Layering.TheTreeKeepsTheRule Layering.EachBreachIsCaught PROPERTIES LABELS layering)
  set_tests_properties(Layering.EachBreachIsCaught PROPERTIES PASS_REGULAR_EXPRESSION
    "engine/core/reaches_the_server.hpp:2: includes \"server/app/map_store.hpp\".*engine/global/search_with_smoothing.cpp:2: includes \"engine/smooth/bspline.hpp\".*engine/global/search_with_smoothing.cpp:3: includes <nlohmann/json.hpp>.*server/http/reaches_the_cli.cpp:2: includes \"server/cli/commands.hpp\".*experiments/reaches_the_server.cpp:2: includes \"server/app/map_store.hpp\".*web/js/a.js -> web/js/b.js -> web/js/a.js.*layering: 6 breach")
endif()

# The slowest discovered tests start first in a parallel run (tests/slowest_first.cmake).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/slowest_first.cmake)
