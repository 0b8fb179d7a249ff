# The engine's readers and checks of outside input: the files it reads (ROS and Moving AI
# maps, point clouds, through the whole import) and the parameters a request carries. Their
# objects are drift_engine's; they are a library of their own so that the fuzzers' coverage
# instrumentation is on them and not on the planning code (drift_fuzz_coverage).
add_library(drift_engine_inputs OBJECT
  core/file_io.cpp
  grid/ros_map_io.cpp
  grid/map_image.cpp
  grid/movingai_io.cpp
  grid/map_file.cpp
  grid/tile_directory.cpp
  global/search_params.cpp
  smooth/smoothing_params.cpp
  robot/robot_params.cpp
  local/dwa_params.cpp
  nav/fusion_params.cpp
  cloud/import_params.cpp
  cloud/roadway_cloud.cpp
  cloud/cloud_import.cpp
  cloud/cloud_file_checks.cpp
  cloud/cloud_load.cpp
  cloud/lzf_stream.cpp
  cloud/level_plane.cpp
  cloud/height_bands.cpp
  cloud/cloud_raster.cpp
  cloud/raster_cleanup.cpp
  cloud/voxel_thinning.cpp
  cloud/ground_map.cpp
  cloud/up_axis.cpp
  cloud/cloud_file.cpp
)
target_include_directories(drift_engine_inputs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drift_engine_inputs PUBLIC Eigen3::Eigen PRIVATE opencv_core opencv_imgproc ${PCL_LIBRARIES} PNG::PNG ZLIB::ZLIB)
target_include_directories(drift_engine_inputs SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_compile_definitions(drift_engine_inputs PRIVATE ${PCL_DEFINITIONS})
drift_fuzz_coverage(drift_engine_inputs)

# drift_engine: the planning library. Eigen and OpenCV only (PCL in cloud/); no networking,
# JSON or threads.
add_library(drift_engine STATIC
  core/engine_error.cpp
  core/memory_policy.cpp
  core/polyline.cpp
  core/convex_polygon.cpp
  grid/occupancy_grid.cpp
  grid/distance_field.cpp
  grid/squared_distance.cpp
  grid/roadway_width.cpp
  grid/point_clearance.cpp
  grid/roadway_layout.cpp
  grid/roadway_generator.cpp
  grid/mine_level_generator.cpp
  grid/free_space_skeleton.cpp
  grid/skeleton_pixels.cpp
  grid/roadway_graph.cpp
  grid/map_tiles.cpp
  global/heuristic.cpp
  global/astar.cpp
  global/width_penalty.cpp
  global/planning_map.cpp
  global/corridor_search.cpp
  global/landmark_heuristic.cpp
  nav/route_planner.cpp
  metrics/path_metrics.cpp
  metrics/path_shape.cpp
  smooth/bspline.cpp
  smooth/banded_ldlt.cpp
  smooth/spline_fit.cpp
  smooth/path_complexity.cpp
  smooth/adaptive_smoother.cpp
  robot/footprint.cpp
  robot/footprint_checker.cpp
  robot/heading_masks.cpp
  robot/footprint_gap.cpp
  local/obstacles.cpp
  local/prediction.cpp
  local/safety_layer.cpp
  local/local_path_field.cpp
  local/rollout.cpp
  local/dwa_planner.cpp
  agents/agent.cpp
  agents/agent_router.cpp
  agents/agent_set.cpp
  nav/route_follower.cpp
  nav/movers.cpp
  nav/obstacle_world.cpp
  nav/progress_watch.cpp
  nav/run_recorder.cpp
  nav/run_route.cpp
  nav/simulation.cpp
  nav/scenario_generator.cpp
  nav/random_pairs.cpp
  nav/start_manoeuvre.cpp
  nav/recovery.cpp
)
# The inputs' objects go into this library, and their include folder and links (PCL's among
# them) are this library's too, as the server's sockets are the server library's.
target_link_libraries(drift_engine PUBLIC drift_engine_inputs PRIVATE opencv_core opencv_imgproc)
target_include_directories(drift_engine SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
