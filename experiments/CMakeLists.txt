# drift_experiments: the paper's experiments rebuilt (`drift experiments`). Engine calls,
# tables and pictures; no networking or JSON.
find_package(Threads REQUIRED)
add_library(drift_experiments STATIC
  experiment_maps.cpp
  route_tables.cpp
  dwa_table.cpp
  experiment_runner.cpp
  report_summary.cpp
  paper_claims.cpp
  report_format.cpp
  report_csv.cpp
  report_pictures.cpp
  report_markdown.cpp
  report_writer.cpp
)
target_include_directories(drift_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(drift_experiments SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(drift_experiments PUBLIC drift_engine Threads::Threads PRIVATE opencv_core opencv_imgproc)
