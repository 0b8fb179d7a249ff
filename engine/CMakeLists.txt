# drift_engine: the planning library. Eigen and OpenCV only; no networking, JSON or threads.
add_library(drift_engine STATIC
  core/engine_error.cpp
  core/file_io.cpp
  core/polyline.cpp
  core/convex_polygon.cpp
  grid/occupancy_grid.cpp
  grid/distance_field.cpp
  grid/roadway_width.cpp
  grid/ros_map_io.cpp
  grid/movingai_io.cpp
  grid/point_clearance.cpp
  grid/map_file.cpp
  grid/roadway_layout.cpp
  grid/roadway_generator.cpp
  global/heuristic.cpp
  global/search_params.cpp
  global/astar.cpp
  global/width_penalty.cpp
  global/planning_map.cpp
  nav/route_planner.cpp
  metrics/path_metrics.cpp
  metrics/path_shape.cpp
  smooth/bspline.cpp
  smooth/banded_ldlt.cpp
  smooth/spline_fit.cpp
  smooth/path_complexity.cpp
  smooth/smoothing_params.cpp
  smooth/adaptive_smoother.cpp
  robot/robot_params.cpp
  robot/footprint.cpp
  robot/footprint_checker.cpp
  robot/heading_masks.cpp
  robot/footprint_gap.cpp
  local/obstacles.cpp
  local/prediction.cpp
  local/safety_layer.cpp
  local/dwa_params.cpp
  local/local_path_field.cpp
  local/rollout.cpp
  local/dwa_planner.cpp
  agents/agent.cpp
  agents/agent_router.cpp
  agents/agent_set.cpp
  nav/fusion_params.cpp
  nav/route_follower.cpp
  nav/movers.cpp
  nav/simulation.cpp
  nav/scenario_generator.cpp
  nav/random_pairs.cpp
  nav/start_manoeuvre.cpp
  nav/recovery.cpp
  cloud/import_params.cpp
  cloud/roadway_cloud.cpp
  cloud/cloud_import.cpp
  cloud/voxel_thinning.cpp
  cloud/ground_map.cpp
  cloud/up_axis.cpp
  cloud/cloud_file.cpp
)
target_include_directories(drift_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drift_engine PUBLIC Eigen3::Eigen PRIVATE ${OpenCV_LIBS} ${PCL_LIBRARIES})
target_include_directories(drift_engine SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(drift_engine PRIVATE ${PCL_DEFINITIONS})
