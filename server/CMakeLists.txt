# drift_server: every front door (the CLI now, HTTP and WebSocket later) and no algorithm.
add_library(drift_server STATIC
  cli/cli_args.cpp
  cli/plan_command.cpp
  cli/generate_command.cpp
  cli/simulate_command.cpp
  cli/import_command.cpp
  codec/engine_json.cpp
  codec/json_reader.cpp
  codec/sim_json.cpp
)
target_include_directories(drift_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drift_server PUBLIC drift_engine nlohmann_json::nlohmann_json)

add_executable(drift cli/main.cpp)
target_link_libraries(drift PRIVATE drift_server)
