// The report's pictures: map overlays and the width heat map as PNG (drawn with OpenCV), the velocity
// curves as SVG.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "experiments/report_format.hpp"
#include "experiments/report_writer.hpp"
#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "engine/grid/map_image.hpp"

namespace drift::experiments {

namespace {

constexpr int kMaxWidthPx = 900;

// Pixels of a map region drawn at a scale; y up in the world, down in the image.
struct View {
  const OccupancyGrid* grid;
  int x0, y0, w, h;  // the region in cells
  double scale;      // pixels per cell
  cv::Point px(Point2 p) const {
    const double cx = (p.x - grid->origin().x) / grid->resolution() - x0;
    const double cy = (p.y - grid->origin().y) / grid->resolution() - y0;
    return {static_cast<int>(std::lround(cx * scale)), static_cast<int>(std::lround((h - cy) * scale))};
  }
  double px_per_m() const { return scale / grid->resolution(); }
};

View whole_map(const OccupancyGrid& g) {
  return {&g, 0, 0, g.width(), g.height(), std::min(1.0, double(kMaxWidthPx) / g.width())};
}

// The region around some points with a margin [m], scaled to fit kMaxWidthPx.
View around(const OccupancyGrid& g, const std::vector<Point2>& pts, double margin_m) {
  double lo_x = 1e18, lo_y = 1e18, hi_x = -1e18, hi_y = -1e18;
  for (const Point2 p : pts) lo_x = std::min(lo_x, p.x), lo_y = std::min(lo_y, p.y), hi_x = std::max(hi_x, p.x), hi_y = std::max(hi_y, p.y);
  if (pts.empty()) return whole_map(g);
  const double r = g.resolution();
  const int x0 = std::clamp(static_cast<int>((lo_x - margin_m - g.origin().x) / r), 0, g.width() - 1);
  const int y0 = std::clamp(static_cast<int>((lo_y - margin_m - g.origin().y) / r), 0, g.height() - 1);
  const int x1 = std::clamp(static_cast<int>((hi_x + margin_m - g.origin().x) / r) + 1, x0 + 1, g.width());
  const int y1 = std::clamp(static_cast<int>((hi_y + margin_m - g.origin().y) / r) + 1, y0 + 1, g.height());
  const int w = x1 - x0, h = y1 - y0;
  return {&g, x0, y0, w, h, std::min(4.0, double(kMaxWidthPx) / w)};
}

cv::Mat base_image(const View& v) {
  cv::Mat img(v.h, v.w, CV_8UC3);
  for (int y = 0; y < v.h; ++y) {
    for (int x = 0; x < v.w; ++x) {
      const CellState s = v.grid->at({v.x0 + x, v.y0 + y});
      const unsigned char c = s == CellState::Free ? 255 : s == CellState::Occupied ? 70 : 150;
      img.at<cv::Vec3b>(v.h - 1 - y, x) = {c, c, c};
    }
  }
  cv::Mat out;
  cv::resize(img, out, cv::Size(), v.scale, v.scale, v.scale < 1 ? cv::INTER_AREA : cv::INTER_NEAREST);
  return out;
}

void polyline(cv::Mat& img, const View& v, const std::vector<Point2>& pts, cv::Scalar colour, int thickness) {
  std::vector<cv::Point> p;
  p.reserve(pts.size());
  for (const Point2 q : pts) p.push_back(v.px(q));
  if (p.size() >= 2) cv::polylines(img, p, false, colour, thickness, cv::LINE_AA);
}

// A legend box in the top-left corner.
void legend(cv::Mat& img, const std::vector<std::pair<std::string, cv::Scalar>>& items) {
  const int line = 18, pad = 6;
  const int h = pad * 2 + line * static_cast<int>(items.size());
  cv::rectangle(img, {4, 4}, {250, 4 + h}, {255, 255, 255}, cv::FILLED);
  cv::rectangle(img, {4, 4}, {250, 4 + h}, {0, 0, 0}, 1);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int y = 4 + pad + line * static_cast<int>(i) + line / 2;
    cv::line(img, {12, y}, {40, y}, items[i].second, 3, cv::LINE_AA);
    cv::putText(img, items[i].first, {48, y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
}

void write_png(const std::string& path, const cv::Mat& img) {
  cv::Mat rgb;  // OpenCV draws in BGR
  if (img.channels() == 3) cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  else rgb = img.isContinuous() ? img : img.clone();
  write_file_atomically(path, png_bytes(rgb.ptr<std::uint8_t>(0), rgb.cols, rgb.rows, rgb.channels()));
}

const cv::Scalar kColours[] = {{40, 40, 220}, {0, 150, 255}, {200, 120, 0}, {60, 170, 60}, {180, 60, 180}, {120, 120, 0}};

void draw_routes(const std::string& path, const OccupancyGrid& g, const std::vector<NamedPath>& routes,
                 const std::vector<std::string>& wanted) {
  const View v = whole_map(g);
  cv::Mat img = base_image(v);
  std::vector<std::pair<std::string, cv::Scalar>> items;
  int k = 0;
  for (const NamedPath& r : routes) {
    if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), r.label) == wanted.end()) continue;
    const cv::Scalar c = kColours[k++ % 6];
    polyline(img, v, r.points, c, 2);
    items.emplace_back(r.label, c);
  }
  legend(img, items);
  write_png(path, img);
}

// Roadway width W(n) of every free cell, 0 to 8 m on OpenCV's viridis scale.
void draw_width(const std::string& path, const PlanningMap& map) {
  const OccupancyGrid& g = map.grid();
  const View v = whole_map(g);
  cv::Mat value(g.height(), g.width(), CV_8UC1);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      value.at<unsigned char>(g.height() - 1 - y, x) =
          static_cast<unsigned char>(std::clamp(map.roadway_width().width_at({x, y}) / 8.0 * 255.0, 0.0, 255.0));
  cv::Mat colour;
  cv::applyColorMap(value, colour, cv::COLORMAP_VIRIDIS);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (!g.is_free({x, y})) colour.at<cv::Vec3b>(g.height() - 1 - y, x) = {40, 40, 40};
  cv::Mat img;
  cv::resize(colour, img, cv::Size(), v.scale, v.scale, cv::INTER_AREA);
  // A colour bar with its scale.
  cv::Mat bar(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) bar.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
  cv::Mat bar_colour;
  cv::applyColorMap(bar, bar_colour, cv::COLORMAP_VIRIDIS);
  cv::resize(bar_colour, bar_colour, cv::Size(256, 14), 0, 0, cv::INTER_NEAREST);
  cv::rectangle(img, {4, 4}, {300, 44}, {255, 255, 255}, cv::FILLED);
  bar_colour.copyTo(img(cv::Rect(10, 8, 256, 14)));
  for (int m = 0; m <= 8; m += 2)
    cv::putText(img, std::to_string(m), {10 + m * 32 - 4, 38}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "W [m]", {272, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  write_png(path, img);
}

void draw_dwa(const std::string& path, const PlanningMap& map, const MapPictures& pic) {
  std::vector<Point2> extent = pic.dwa_route;
  for (const DwaTrace& t : pic.dwa_traces) extent.insert(extent.end(), t.trail.begin(), t.trail.end());
  const View v = around(map.grid(), extent, 4.0);
  cv::Mat img = base_image(v);
  const double ppm = v.px_per_m();
  for (const StaticObstacle& o : pic.dwa_statics) {
    if (o.is_polygon) {
      std::vector<cv::Point> p;
      for (const Point2 q : o.polygon) p.push_back(v.px(q));
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{p}, {30, 80, 140}, cv::LINE_AA);
    } else {
      cv::circle(img, v.px(o.centre), static_cast<int>(o.radius * ppm), {30, 80, 140}, cv::FILLED, cv::LINE_AA);
    }
  }
  // The agents' trails in the improved run (they keep to the roadways), from where they start.
  for (const DwaTrace& t : pic.dwa_traces) {
    if (t.controller != "improved") continue;
    for (const std::vector<Point2>& trail : t.agent_trails) {
      if (trail.empty()) continue;
      polyline(img, v, trail, {160, 40, 160}, 2);
      cv::circle(img, v.px(trail.front()), 5, {160, 40, 160}, cv::FILLED, cv::LINE_AA);
    }
  }
  polyline(img, v, pic.dwa_route, {150, 150, 150}, 4);
  std::vector<std::pair<std::string, cv::Scalar>> items{{"global route", {150, 150, 150}}};
  const cv::Scalar trail_colour[] = {{40, 40, 220}, {0, 150, 255}, {60, 170, 60}};
  for (std::size_t i = 0; i < pic.dwa_traces.size(); ++i) {
    polyline(img, v, pic.dwa_traces[i].trail, trail_colour[i % 3], 2);
    items.emplace_back(pic.dwa_traces[i].controller, trail_colour[i % 3]);
  }
  items.emplace_back("agents (improved run), from their start", cv::Scalar(160, 40, 160));
  items.emplace_back("static obstacle", cv::Scalar(30, 80, 140));
  legend(img, items);
  write_png(path, img);
}

// v(t), w(t) and the gap to the nearest obstacle, one panel each, one line per controller.
std::string velocity_svg(const MapPictures& pic) {
  const int W = 900, panel = 180, left = 60, top = 20;
  const char* colours[] = {"#dc2828", "#ff9600", "#3caa3c"};
  struct Series {
    const char* name;
    const std::vector<double> DwaTrace::*values;
  };
  const Series series[] = {{"v [m/s]", &DwaTrace::v}, {"w [rad/s]", &DwaTrace::w}, {"gap to nearest obstacle [m]", &DwaTrace::gap}};
  double t_max = 1.0;
  for (const DwaTrace& t : pic.dwa_traces)
    if (!t.t.empty()) t_max = std::max(t_max, t.t.back());
  std::ostringstream o;
  const int H = top + 3 * (panel + 30) + 30;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int s = 0; s < 3; ++s) {
    double lo = 0.0, hi = 0.0;
    for (const DwaTrace& t : pic.dwa_traces)
      for (const double x : t.*series[s].values) lo = std::min(lo, x), hi = std::max(hi, std::min(x, 10.0));
    if (hi - lo < 1e-9) hi = lo + 1.0;
    const int y0 = top + s * (panel + 30);
    o << "<text x=\"" << left << "\" y=\"" << y0 - 4 << "\">" << series[s].name << "</text>\n";
    o << "<rect x=\"" << left << "\" y=\"" << y0 << "\" width=\"" << W - left - 20 << "\" height=\"" << panel
      << "\" fill=\"none\" stroke=\"#999\"/>\n";
    o << "<text x=\"" << left - 6 << "\" y=\"" << y0 + 10 << "\" text-anchor=\"end\">" << fixed(hi, 2) << "</text>\n";
    o << "<text x=\"" << left - 6 << "\" y=\"" << y0 + panel << "\" text-anchor=\"end\">" << fixed(lo, 2) << "</text>\n";
    for (std::size_t i = 0; i < pic.dwa_traces.size(); ++i) {
      const DwaTrace& t = pic.dwa_traces[i];
      const std::vector<double>& vals = t.*series[s].values;
      o << "<polyline fill=\"none\" stroke=\"" << colours[i % 3] << "\" stroke-width=\"1.3\" points=\"";
      for (std::size_t k = 0; k < vals.size(); ++k) {
        const double x = left + (W - left - 20) * t.t[k] / t_max;
        const double y = y0 + panel * (1.0 - (std::min(vals[k], 10.0) - lo) / (hi - lo));
        o << fixed(x, 1) << ',' << fixed(y, 1) << ' ';
      }
      o << "\"/>\n";
    }
  }
  const int ly = H - 12;
  for (std::size_t i = 0; i < pic.dwa_traces.size(); ++i) {
    const int x = left + 200 * static_cast<int>(i);
    o << "<line x1=\"" << x << "\" y1=\"" << ly - 4 << "\" x2=\"" << x + 24 << "\" y2=\"" << ly - 4 << "\" stroke=\""
      << colours[i % 3] << "\" stroke-width=\"3\"/><text x=\"" << x + 30 << "\" y=\"" << ly << "\">"
      << pic.dwa_traces[i].controller << "</text>\n";
  }
  o << "<text x=\"" << W - 20 << "\" y=\"" << ly << "\" text-anchor=\"end\">t [s], 0 to " << fixed(t_max, 1)
    << "</text>\n</svg>\n";
  return o.str();
}

}  // namespace

PictureFiles write_pictures(const ExperimentResults& res, std::size_t i, const std::string& dir) {
  const ExperimentMap& m = res.maps[i];
  const MapPictures& pic = res.pictures[i];
  PictureFiles f;
  f.map = m.name;
  const OccupancyGrid& g = m.map->grid();
  if (!pic.heuristic_routes.empty()) {
    f.heuristics = m.name + "_heuristics.png";
    draw_routes(dir + "/" + f.heuristics, g, pic.heuristic_routes, {});
  }
  if (!pic.ablation_routes.empty()) {
    f.ablation = m.name + "_routes.png";
    draw_routes(dir + "/" + f.ablation, g, pic.ablation_routes, {"classic", "corner+h+smooth", "corner+g+smooth"});
  }
  f.width = m.name + "_width.png";
  draw_width(dir + "/" + f.width, *m.map);
  if (!pic.dwa_traces.empty()) {
    f.dwa = m.name + "_dwa.png";
    draw_dwa(dir + "/" + f.dwa, *m.map, pic);
    f.velocity = m.name + "_velocity.svg";
    write_file_atomically(dir + "/" + f.velocity, velocity_svg(pic));
  }
  return f;
}

}  // namespace drift::experiments
