#include "engine/cloud/raster_cleanup.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace drift {

namespace {

constexpr std::uint8_t kSet = 255;
// At most this wide, a person's shoulders: a belt conveyor, a trolley or a cabinet is wider [m].
constexpr double kPasserWidth = 0.6;

bool set(const cv::Mat& m, int x, int y) { return m.at<std::uint8_t>(y, x) != 0; }

// A pocket of `m2` in cells (unseen cells are not widened).
double pocket_cells(double m2, const CleanupGeometry& g) { return m2 / (g.resolution * g.resolution); }

// An island of `m2` as the mask holds it: the sparse-cloud widening adds a ring of
// evidence_radius cells round what was there.
double island_cells(double m2, const CleanupGeometry& g) {
  return pocket_cells(m2, g) + 4.0 * g.evidence_radius * std::sqrt(m2) / g.resolution;
}

bool touches_edge(const cv::Mat& stats, int l, int w, int h) {
  const int left = stats.at<int>(l, cv::CC_STAT_LEFT), top = stats.at<int>(l, cv::CC_STAT_TOP);
  return left == 0 || top == 0 || left + stats.at<int>(l, cv::CC_STAT_WIDTH) == w || top + stats.at<int>(l, cv::CC_STAT_HEIGHT) == h;
}

// Clears every cell of the labelled parts marked in `clear`.
void clear_parts(const cv::Mat& labels, const std::vector<char>& clear, cv::Mat& wall_mask, cv::Mat& free_mask) {
  for (int y = 0; y < labels.rows; ++y) {
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l <= 0 || !clear[static_cast<std::size_t>(l)]) continue;
      wall_mask.at<std::uint8_t>(y, x) = 0;
      free_mask.at<std::uint8_t>(y, x) = kSet;
    }
  }
}

int passer_thickness(const CleanupGeometry& g) { return static_cast<int>(std::lround(0.5 * kPasserWidth / g.resolution)) + g.evidence_radius; }

}  // namespace

int cleanup_reach(double max_speck_m2, double max_passer_m2, const CleanupGeometry& g) {
  auto cells = [](double n) { return static_cast<int>(std::ceil(n)); };
  // Each term: a part's span, the neighbours its counts read, and what those were built from.
  const int pockets = max_speck_m2 > 0.0 ? cells(pocket_cells(max_speck_m2, g)) + 2 : 0;
  const int over = 2;  // reaching_over's 5 x 5
  const int passers = max_passer_m2 > 0.0 ? cells(island_cells(max_passer_m2, g)) + passer_thickness(g) + 3 : 0;
  const int specks = max_speck_m2 > 0.0 ? cells(island_cells(max_speck_m2, g)) + 2 : 0;
  return over + pockets + passers + specks;
}

cv::Mat reaching_over(const cv::Mat& above_seen) {
  cv::Mat near;
  cv::dilate(above_seen, near, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  return near;
}

void fill_unseen_pockets(const cv::Mat& wall_mask, cv::Mat& free_mask, double max_m2, const CleanupGeometry& g) {
  const int w = wall_mask.cols, h = wall_mask.rows;
  cv::Mat unknown = (wall_mask == 0) & (free_mask == 0), labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(unknown, labels, stats, centroids, 4, CV_32S);
  const double pocket = pocket_cells(max_m2, g);
  // A pocket among walls is rock, not floor: only those bordered more by free cells.
  std::vector<int> free_side(static_cast<std::size_t>(n), 0), wall_side(static_cast<std::size_t>(n), 0);
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const int l = labels.at<int>(y, x);
      if (l <= 0) continue;
      const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        free_side[static_cast<std::size_t>(l)] += set(free_mask, nx[k], ny[k]);
        wall_side[static_cast<std::size_t>(l)] += set(wall_mask, nx[k], ny[k]);
      }
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int l = labels.at<int>(y, x);
      if (l <= 0 || l >= n || stats.at<int>(l, cv::CC_STAT_AREA) > pocket) continue;
      if (free_side[static_cast<std::size_t>(l)] <= wall_side[static_cast<std::size_t>(l)] || touches_edge(stats, l, w, h)) continue;
      free_mask.at<std::uint8_t>(y, x) = kSet;
    }
  }
}

void clear_passers_by(cv::Mat& wall_mask, cv::Mat& free_mask, const cv::Mat& floor_seen, const cv::Mat& head_seen,
                      const cv::Mat& over, double max_m2, const CleanupGeometry& g) {
  const int w = wall_mask.cols, h = wall_mask.rows;
  // Wall cells that reach over a person's height are kept; the rest are candidates, in parts
  // joined side to side (so that people beside a wall part from it).
  cv::Mat candidate = wall_mask & ~over, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(candidate, labels, stats, centroids, 4, CV_32S);
  // The floor seen at a cell: within its 3 x 3 cells at the least, since at about a point a
  // cell a dense cloud leaves a third of the bare floor's cells without one.
  cv::Mat floor_near = floor_seen > 0;
  if (g.evidence_radius == 0) cv::dilate(floor_near, floor_near, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  // Free beside it: a free cell within one (the floor's points leave single cells unseen).
  cv::Mat free_near;
  cv::dilate(free_mask, free_near, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  std::vector<std::int64_t> seen(static_cast<std::size_t>(n), 0), head(static_cast<std::size_t>(n), 0), free_side(static_cast<std::size_t>(n), 0),
      unknown_side(static_cast<std::size_t>(n), 0);
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      const int l = labels.at<int>(y, x);
      if (l <= 0) continue;
      seen[static_cast<std::size_t>(l)] += set(floor_near, x, y);
      head[static_cast<std::size_t>(l)] += set(head_seen, x, y);
      const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
      for (int k = 0; k < 4; ++k) {
        if (set(wall_mask, nx[k], ny[k])) continue;  // its own cells, or the anchored wall it leans on
        ++(set(free_near, nx[k], ny[k]) ? free_side : unknown_side)[static_cast<std::size_t>(l)];
      }
    }
  }
  // Thicker than a person (widening included): a disc that wide fits in the part, so some
  // of it is left after eroding by that disc.
  const int thickest = passer_thickness(g);
  cv::Mat core;
  cv::erode(candidate, core, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * thickest + 1, 2 * thickest + 1}));
  std::vector<char> thick(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (set(core, x, y)) thick[static_cast<std::size_t>(labels.at<int>(y, x))] = 1;
    }
  }
  const double most = island_cells(max_m2, g);
  std::vector<char> passer(static_cast<std::size_t>(n), 0);
  for (int l = 1; l < n; ++l) {
    const auto i = static_cast<std::size_t>(l);
    const double area = stats.at<int>(l, cv::CC_STAT_AREA);
    const double open = static_cast<double>(free_side[i] + unknown_side[i]);
    passer[i] = area <= most && !thick[i] && !touches_edge(stats, l, w, h) && static_cast<double>(seen[i]) >= 0.8 * area &&
                static_cast<double>(head[i]) >= 0.3 * area && open > 0 &&
                static_cast<double>(unknown_side[i]) <= 0.15 * open;
  }
  clear_parts(labels, passer, wall_mask, free_mask);
}

void drop_specks(cv::Mat& wall_mask, cv::Mat& free_mask, const cv::Mat& over, double max_m2, const CleanupGeometry& g) {
  const int w = wall_mask.cols, h = wall_mask.rows;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(wall_mask, labels, stats, centroids, 8, CV_32S);
  std::vector<char> alone(static_cast<std::size_t>(n), 1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (set(wall_mask, x, y) && set(over, x, y)) alone[static_cast<std::size_t>(labels.at<int>(y, x))] = 0;  // a prop to the roof
      if (set(wall_mask, x, y) || set(free_mask, x, y)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < w && ny < h) alone[static_cast<std::size_t>(labels.at<int>(ny, nx))] = 0;
        }
      }
    }
  }
  const double most = island_cells(max_m2, g);
  alone[0] = 0;
  for (int l = 1; l < n; ++l) alone[static_cast<std::size_t>(l)] &= stats.at<int>(l, cv::CC_STAT_AREA) <= most;
  clear_parts(labels, alone, wall_mask, free_mask);
}

}  // namespace drift
