#pragma once
// Levelling a scan taken with a tilted scanner: the largest near-level plane (PCL's RANSAC)
// turned onto z = 0, only when it holds a tenth of the scan. Real grade and ramp scans come
// from SLAM already level, and in them the largest plane was a ramp's section.
#include <vector>

#include "engine/cloud/import_params.hpp"
#include "engine/cloud/voxel_thinning.hpp"

namespace drift {

// The lower of the (up to) two largest near-horizontal planes, on an even sample of at most
// 200 k points: a x + b y + c z + d = 0, unit normal up. False when none holds a tenth.
bool fit_level_plane(const std::vector<ScanPoint>& points, const ImportParams& p, double plane[4]);
// Turns the plane's normal onto +z and lifts the plane to z = 0.
void level_points(std::vector<ScanPoint>& points, const double plane[4]);
double plane_tilt_deg(const double plane[4]);
// The tilt of a least-squares plane through the points (0 for fewer than 3).
double fitted_tilt_deg(const std::vector<ScanPoint>& points);

}  // namespace drift
