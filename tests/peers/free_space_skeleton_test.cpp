// The free-space skeleton is OpenCV's Zhang-Suen thinning (ximgproc) pixel for pixel.
#include "engine/grid/free_space_skeleton.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/ximgproc.hpp>
#include <string>

#include "engine/grid/ros_map_io.hpp"

namespace drift {
namespace {

std::vector<std::uint8_t> opencv_thinning(const OccupancyGrid& g) {
  cv::Mat in(g.height(), g.width(), CV_8UC1);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) in.at<std::uint8_t>(y, x) = g.is_free({x, y}) ? 255 : 0;
  }
  cv::Mat out;
  cv::ximgproc::thinning(in, out, cv::ximgproc::THINNING_ZHANGSUEN);
  std::vector<std::uint8_t> v(static_cast<std::size_t>(g.cell_count()));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) v[static_cast<std::size_t>(y) * g.width() + x] = out.at<std::uint8_t>(y, x) ? 1 : 0;
  }
  return v;
}

TEST(FreeSpaceSkeleton, IsOpenCvsZhangSuenThinning) {
  for (const char* id : {"demo", "mine_a"}) {
    const OccupancyGrid g = read_ros_map(std::string(DRIFT_MAPS_DIR) + "/" + id + ".yaml");
    const std::vector<std::uint8_t> ours = free_space_skeleton(g), theirs = opencv_thinning(g);
    std::size_t differ = 0, on = 0;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      differ += ours[i] != theirs[i];
      on += theirs[i];
    }
    EXPECT_EQ(differ, 0u) << id;
    EXPECT_GT(on, 1000u) << id;
  }
}

}  // namespace
}  // namespace drift
