#include "engine/cloud/level_plane.hpp"

#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace drift {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// RANSAC for a plane within max_floor_tilt of level, its coefficients refined by least
// squares and its inliers taken again at the refined plane: what pcl::SACSegmentation does
// with setOptimizeCoefficients, from PCL's sample-consensus library alone (the segmentation
// library it lives in costs each process start 60 ms in the dynamic loader, README).
bool ransac_level_plane(const Cloud::Ptr& cloud, const ImportParams& p, Eigen::VectorXf& plane, pcl::Indices& inliers) {
  auto model = std::make_shared<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>(cloud);
  model->setAxis(Eigen::Vector3f(0, 0, 1));
  model->setEpsAngle(p.max_floor_tilt * std::numbers::pi / 180.0);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, p.floor_threshold);
  ransac.setMaxIterations(p.ransac_iterations);
  if (!ransac.computeModel()) return false;
  ransac.getInliers(inliers);
  Eigen::VectorXf coarse;
  ransac.getModelCoefficients(coarse);
  model->optimizeModelCoefficients(inliers, coarse, plane);
  model->selectWithinDistance(plane, p.floor_threshold, inliers);
  return plane.size() == 4;
}

}  // namespace

bool fit_level_plane(const std::vector<ScanPoint>& points, const ImportParams& p, double out[4]) {
  std::vector<Eigen::Vector4d> planes;
  std::vector<std::size_t> sizes;
  Cloud::Ptr rest(new Cloud);
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 50000);
  for (std::size_t i = 0; i < points.size(); i += stride) rest->push_back({points[i].x, points[i].y, points[i].z});
  for (int round = 0; round < 2 && rest->size() > 100; ++round) {
    pcl::Indices inliers;
    Eigen::VectorXf coeff;
    if (!ransac_level_plane(rest, p, coeff, inliers) || inliers.size() < 100) break;
    Eigen::Vector4d plane = coeff.cast<double>();
    plane /= plane.head<3>().norm();
    if (plane[2] < 0) plane = -plane;  // normal up
    planes.push_back(plane);
    sizes.push_back(inliers.size());
    std::vector<bool> on_plane(rest->size(), false);
    for (const auto i : inliers) on_plane[static_cast<std::size_t>(i)] = true;
    Cloud::Ptr next(new Cloud);
    for (std::size_t i = 0; i < rest->size(); ++i) {
      if (!on_plane[i]) next->push_back((*rest)[i]);
    }
    rest = next;
  }
  // Levelling by a plane is right for a tilted scanner over a level floor, where the floor
  // is one plane holding much of the scan (28 % of the synthetic clouds' points). On real
  // scans of grades and ramps the largest plane held 3-4 % and was a ramp's section: those
  // maps come from SLAM, already level, and are left so.
  if (planes.empty() || sizes[0] * 10 < rest->size() + sizes[0] + (sizes.size() > 1 ? sizes[1] : 0)) return false;
  Eigen::Vector4d floor = planes[0];
  // The second plane counts as the roof only when it is parallel and comparable in size;
  // then the floor is whichever lies below the other.
  if (planes.size() == 2 && sizes[1] * 4 > sizes[0] && planes[0].head<3>().dot(planes[1].head<3>()) > 0.99) {
    const Eigen::Vector3d on1 = -planes[1][3] * planes[1].head<3>();
    const double above = planes[0].head<3>().dot(on1) + planes[0][3];
    if (above < 0) floor = planes[1];
  }
  for (int k = 0; k < 4; ++k) out[k] = floor[k];
  return true;
}


void level_points(std::vector<ScanPoint>& points, const double plane[4]) {
  const Eigen::Vector3d normal(plane[0], plane[1], plane[2]);
  const Eigen::Matrix3d rot = Eigen::Quaterniond::FromTwoVectors(normal, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (ScanPoint& q : points) {
    const Eigen::Vector3d v = rot * Eigen::Vector3d(q.x, q.y, q.z);
    q = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z() + plane[3])};
  }
}

double plane_tilt_deg(const double plane[4]) { return std::acos(std::min(1.0, std::abs(plane[2]))) * 180.0 / std::numbers::pi; }

double fitted_tilt_deg(const std::vector<ScanPoint>& points) {
  if (points.size() < 3) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const ScanPoint& q : points) mean += Eigen::Vector3d(q.x, q.y, q.z);
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const ScanPoint& q : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(q.x, q.y, q.z) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  return std::acos(std::min(1.0, std::abs(eig.eigenvectors().col(0).z()))) * 180.0 / std::numbers::pi;
}

}  // namespace drift
