# drift_server: the network front doors (HTTP, WebSocket, Foxglove) and no algorithm.
find_package(Threads REQUIRED)
# The sockets: the files that hold Boost.Beast and Asio streams and only move bytes. Under
# the sanitizers they are compiled at -O0, as their template instantiations are most of the
# sanitizer build's time: the server library took 185 CPU s of its 455, and takes 124 s so,
# while the server suites take 14 CPU s more (158 -> 172). The rest stays at -O1: the whole
# library at -O0 cut the REST and WebSocket parsers' fuzzing to a quarter of its executions.
add_library(drift_server_sockets OBJECT
  app/worker_pool.cpp
  http/http_session.cpp
  http/http_server.cpp
  ws/websocket_options.cpp
  ws/ws_session.cpp
  ws/foxglove_session.cpp
)
target_include_directories(drift_server_sockets PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(drift_server_sockets SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})
target_link_libraries(drift_server_sockets PUBLIC drift_engine nlohmann_json::nlohmann_json Threads::Threads)
if(DRIFT_SANITIZE)
  target_compile_options(drift_server_sockets PRIVATE -O0)
endif()

add_library(drift_server STATIC
  codec/json_text.cpp
  codec/points_json.cpp
  codec/ws_messages.cpp
  codec/engine_json.cpp
  codec/json_reader.cpp
  codec/sim_json.cpp
  codec/robot_json.cpp
  codec/bounded_json.cpp
  codec/request_json.cpp
  codec/base64.cpp
  codec/grid_bytes.cpp
  codec/graph_json.cpp
  app/utc_time.cpp
  app/api_error.cpp
  app/serve_config.cpp
  app/map_store.cpp
  app/map_json.cpp
  app/job_registry.cpp
  app/server_metrics.cpp
  app/planner_cache.cpp
  app/run_store.cpp
  app/random_id.cpp
  http/http_target.cpp
  http/rest_support.cpp
  http/rest_routes.cpp
  http/rest_api.cpp
  http/service_routes.cpp
  http/map_routes.cpp
  http/run_routes.cpp
  http/static_files.cpp
  http/openapi.cpp
  ws/ws_command.cpp
  ws/outgoing_queue.cpp
  ws/plan_stream.cpp
  ws/sim_pacer.cpp
  ws/sim_run.cpp
  foxglove/mcap_writer.cpp
  foxglove/foxglove_schemas.cpp
  foxglove/topics.cpp
  foxglove/topic_messages.cpp
  foxglove/run_publisher.cpp
  foxglove/mcap_sink.cpp
  foxglove/simulation_recording.cpp
  foxglove/foxglove_hub.cpp
  foxglove/client_queue.cpp
)
# The sockets' objects go into this library, and their include folders and links (above)
# are this library's too.
target_link_libraries(drift_server PUBLIC drift_server_sockets)
# The REST, WebSocket and HTTP-target fuzzers feed this library's decoders.
drift_fuzz_coverage(drift_server)

# drift_cli: the command line, the one front door that also runs the paper's experiments.
add_library(drift_cli STATIC
  cli/cli_args.cpp
  cli/robot_args.cpp
  cli/plan_command.cpp
  cli/generate_command.cpp
  cli/simulate_command.cpp
  cli/import_command.cpp
  cli/serve_command.cpp
  cli/experiments_command.cpp
)
target_link_libraries(drift_cli PUBLIC drift_server drift_experiments)

add_executable(drift cli/main.cpp)
target_link_libraries(drift PRIVATE drift_cli)
if(DRIFT_TSAN)
  target_link_libraries(drift PRIVATE drift_tsan_defaults)
endif()
