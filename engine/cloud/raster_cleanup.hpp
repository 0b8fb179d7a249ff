#pragma once
// The clean-up of a rasterised scan, on its wall and free masks (8-bit, 255 = set), in the
// order the import applies them:
// - unseen pockets: small pockets of nothing seen inside free space (the floor in the shadow
//   of what stood there) are floor;
// - passers-by: what stood in the roadway only while the scanner went by (the person carrying
//   a handheld scanner, seen at each step, or people walking past) is not an obstacle. A
//   SLAM map holds no time to tell them by, so they are told by what is seen round them: the
//   floor was seen under them (at other moments), they stand a person's height (returns
//   from their heads and shoulders, 1.4 m up to wall_max) and nothing stands over them
//   higher, they are no wider than a person's shoulders, and they stand in free space. A
//   wall, a prop or a cabinet hides the floor beneath it or reaches higher; an ore heap hides
//   its floor; a belt conveyor or a trolley on legs stands lower. The idea is the
//   visibility test of dynamic-point removal (ERASOR, Lim et al., RA-L 2021: ground seen in a
//   bin that also holds points marks those points as dynamic), without the scans' poses;
// - specks: small occupied islands alone in free space go, unless they reach over a person's
//   height (a prop to the roof).
#include <cstdint>
#include <opencv2/core/mat.hpp>

namespace drift {

struct CleanupGeometry {
  double resolution = 0.1;   // the cells [m]
  int evidence_radius = 0;   // cells round each cell whose points count for it (sparse clouds)
};

// How far, in cells, the three rules below (run in that order, each skipped at a limit of 0)
// reach: a rule's decision at a cell depends on the masks no farther away, since a part
// it may change is at most its limit in cells and so spans no more. A window of the masks
// with this many cells round a core (the grid's own edges excepted) decides the core as the
// whole grid would; the window's inexact edge cells only ever lie in parts too big to change.
int cleanup_reach(double max_speck_m2, double max_passer_m2, const CleanupGeometry& g);

// Cells with something over them (a point of the band above the walls, 8-bit) within two
// cells: a wall leans and a roof comes down, so what stands beside such points reaches
// higher too. What the two rules below take as `over`.
cv::Mat reaching_over(const cv::Mat& above_seen);

// Small pockets of nothing seen (at most max_m2), bordered more by free cells than by walls
// and away from the grid's edge, become free.
void fill_unseen_pockets(const cv::Mat& wall_mask, cv::Mat& free_mask, double max_m2, const CleanupGeometry& g);

// Wall cells not `over` (reaching_over) form candidate parts (4-connected); a part of at most max_m2 and at most 0.6 m thick, with
// the floor seen under at least 80 % of its cells and a head's height in at least 30 % of
// them, bordered by free space (at most 15 % of its open border unknown), is cleared to
// free. floor_seen and head_seen are where any point of those bands is (8-bit), widened as
// the walls are.
void clear_passers_by(cv::Mat& wall_mask, cv::Mat& free_mask, const cv::Mat& floor_seen, const cv::Mat& head_seen,
                      const cv::Mat& over, double max_m2, const CleanupGeometry& g);

// Occupied islands of at most max_m2 that touch no unknown cell and no cell `over` become
// free. (The passer-by and speck rules only ever turn wall cells free: what they clear in a
// region is the walls it loses.)
void drop_specks(cv::Mat& wall_mask, cv::Mat& free_mask, const cv::Mat& over, double max_m2, const CleanupGeometry& g);

}  // namespace drift
