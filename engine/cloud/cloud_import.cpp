#include "engine/cloud/cloud_import.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "engine/cloud/ground_map.hpp"
#include "engine/cloud/up_axis.hpp"
#include "engine/cloud/voxel_thinning.hpp"
#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kPi = 3.14159265358979323846;

class Stages {
 public:
  Stages(ImportReport& report, ImportObserver* observer, const CancelToken* cancel)
      : report_(report), observer_(observer), cancel_(cancel), t0_(std::chrono::steady_clock::now()), last_(t0_) {}
  // Ends a stage; false when the import was cancelled.
  bool done(const std::string& name, std::int64_t points, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    report_.stages.push_back({name, points, std::chrono::duration<double, std::milli>(now - last_).count()});
    report_.total_ms = std::chrono::duration<double, std::milli>(now - t0_).count();
    last_ = now;
    if (observer_) observer_->on_progress(name, fraction);
    return !(cancel_ && cancel_->cancelled());
  }

 private:
  ImportReport& report_;
  ImportObserver* observer_;
  const CancelToken* cancel_;
  std::chrono::steady_clock::time_point t0_, last_;
};

[[noreturn]] void bad_file(const std::string& path, const std::string& why) {
  throw EngineError(ErrorCode::InvalidFormat, "'" + path + "': " + why);
}

// Text from a file, safe to put in a message: bytes outside printable ASCII become '?'.
std::string printable(std::string s) {
  for (char& c : s) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return s;
}

// Checks a PCD header strictly before PCL reads the file: PCL's reader was seen to crash on
// headers with a mangled key or inconsistent sizes. Every line must be a known field; FIELDS,
// SIZE, TYPE and COUNT must agree; WIDTH x HEIGHT must equal POINTS; the data must be as
// large as the header says (for binary_compressed, the sizes in front of the stream).
// Returns POINTS; throws EngineError(InvalidFormat) naming the problem.
std::int64_t check_pcd_header(const std::string& path, std::int64_t max_points) {
  auto bad = [&](const std::string& why) -> std::int64_t { bad_file(path, "not a valid PCD file: " + why); };
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::int64_t width = -1, height = -1, points = -1;
  std::vector<std::string> fields, types;
  std::vector<long long> sizes, counts;
  std::string data;
  std::uint64_t offset = 0;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    offset += line.size() + 1;
    // A header line of only a carriage return made PCL's reader dereference null (found by
    // fuzz_cloud_import); blank lines holding whitespace are refused before it sees them.
    if (!line.empty() && line.find_first_not_of(" \t\r\v\f") == std::string::npos)
      bad("a blank header line holding whitespace");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::string key, word;
    f >> key;
    auto numbers = [&](std::vector<long long>& out) {
      long long v;
      while (f >> v) out.push_back(v);
      if (!f.eof()) bad("the " + key + " line has a value that is not a number");
    };
    auto one = [&](std::int64_t& out) {
      long long v;
      if (!(f >> v) || v < 0 || (f >> word)) bad("the " + key + " line must hold one number >= 0");
      out = v;
    };
    if (key == "VERSION") continue;
    if (key == "FIELDS" || key == "COLUMNS") {
      while (f >> word) fields.push_back(word);
    } else if (key == "SIZE") {
      numbers(sizes);
    } else if (key == "TYPE") {
      while (f >> word) types.push_back(word);
    } else if (key == "COUNT") {
      numbers(counts);
    } else if (key == "WIDTH") {
      one(width);
    } else if (key == "HEIGHT") {
      one(height);
    } else if (key == "POINTS") {
      one(points);
    } else if (key == "VIEWPOINT") {
      continue;
    } else if (key == "DATA") {
      f >> data;
      // PCL's header reader does not stop at DATA: it goes on while lines begin with a
      // header keyword (or are comments), and fields redefined there made it copy past its
      // buffers (found by fuzz_cloud_import). Such a file is refused here.
      for (int k = 0; k < 64 && std::getline(in, line); ++k) {
        if (line.empty() || line[0] == '#' || line == "\r") continue;
        for (const char* kw : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT",
                               "POINTS", "DATA"})
          if (line.rfind(kw, 0) == 0) bad("header fields after the DATA line");
        break;
      }
      in.clear();
      in.seekg(static_cast<std::streamoff>(offset));
      break;
    } else {
      bad("unknown header field '" + printable(key.substr(0, 24)) + "'");
    }
  }
  if (data.empty()) return bad("no DATA line");
  if (data != "ascii" && data != "binary" && data != "binary_compressed") return bad("unknown DATA '" + printable(data.substr(0, 20)) + "'");
  if (fields.empty() || fields.size() > 64) return bad("FIELDS must list 1 to 64 fields");
  if (sizes.size() != fields.size() || types.size() != fields.size()) return bad("FIELDS, SIZE and TYPE do not agree");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) return bad("FIELDS and COUNT do not agree");
  std::int64_t point_step = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8) return bad("a SIZE must be 1, 2, 4 or 8");
    if (types[i] != "F" && types[i] != "I" && types[i] != "U") return bad("a TYPE must be F, I or U");
    if (counts[i] < 1 || counts[i] > 4096) return bad("a COUNT must be in 1..4096");
    point_step += sizes[i] * counts[i];
  }
  if (width < 0 || height < 0) return bad("missing WIDTH or HEIGHT");
  if (points < 0) points = width * height;
  if (width * height != points) return bad("WIDTH x HEIGHT does not equal POINTS");
  if (points > max_points) {
    throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(points) +
                                               " points, over the limit of " + std::to_string(max_points));
  }
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  const std::uint64_t body = file_size > offset ? file_size - offset : 0;
  if (data == "binary" && body < static_cast<std::uint64_t>(points) * static_cast<std::uint64_t>(point_step)) {
    return bad("it holds fewer points than its header says");
  }
  if (data == "binary_compressed") {
    std::uint32_t sizes_in_front[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes_in_front), sizeof sizes_in_front);
    if (in.gcount() != static_cast<std::streamsize>(sizeof sizes_in_front)) return bad("the compressed data is missing");
    if (static_cast<std::uint64_t>(sizes_in_front[1]) != static_cast<std::uint64_t>(points) * static_cast<std::uint64_t>(point_step)) {
      return bad("the compressed data's size does not match the header");
    }
    if (sizes_in_front[0] + sizeof sizes_in_front > body) return bad("it holds less compressed data than it says");
  }
  return points;
}

// The PLY header, checked before PCL's reader allocates for it: element counts must be
// numbers >= 0 within the point limit and the file long enough to hold them (a count of -6
// made PCL allocate 32 GB, found by fuzz_cloud_import).
void check_ply_header(const std::string& path, std::int64_t max_points) {
  auto bad = [&](const std::string& why) { bad_file(path, "not a valid PLY file: " + why); };
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  std::uint64_t offset = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> elements;  // count, fixed bytes an item (-1: has a list)
  bool ended = false;
  for (int n = 0; n < 256 && std::getline(in, line); ++n) {
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream f(line);
    std::string key, word;
    f >> key;
    if (key == "format") {
      f >> format;
    } else if (key == "element") {
      f >> word >> word;
      if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
        bad("an element count must be a number >= 0");
      const std::int64_t count = std::stoll(word);
      if (count > max_points) {
        throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(count) +
                                                   " elements, over the limit of " + std::to_string(max_points));
      }
      elements.push_back({count, 0});
    } else if (key == "property") {
      if (elements.empty()) bad("a property before any element");
      f >> word;
      std::int64_t bytes = 0;
      if (word == "list") bytes = -1;
      else if (word == "char" || word == "uchar" || word == "int8" || word == "uint8") bytes = 1;
      else if (word == "short" || word == "ushort" || word == "int16" || word == "uint16") bytes = 2;
      else if (word == "int" || word == "uint" || word == "float" || word == "int32" || word == "uint32" || word == "float32") bytes = 4;
      else if (word == "double" || word == "float64") bytes = 8;
      else bad("unknown property type '" + printable(word.substr(0, 16)) + "'");
      auto& item = elements.back().second;
      item = (bytes < 0 || item < 0) ? -1 : item + bytes;
    } else if (key == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) bad("no end_header line");
  const bool binary = format.rfind("binary", 0) == 0;
  std::int64_t need = 0;  // the least the body can hold: fixed sizes, or a byte (binary) or two (ascii) an item
  for (const auto& [count, bytes] : elements) need += count * (binary ? std::max<std::int64_t>(1, bytes) : 2);
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  if (file_size < offset || file_size - offset < static_cast<std::uint64_t>(need)) bad("it holds fewer elements than its header says");
}

// PCL's readers print and return a negative code on failure; some also throw. Reads into
// `blob` in place: the raw scan is the largest thing an import holds.
void load(const std::string& path, std::int64_t max_points, pcl::PCLPointCloud2& blob) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "': no such file");
  }
  if (std::filesystem::file_size(path, ec) == 0) bad_file(path, "the file is empty");
  std::string magic(4, '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(magic.data(), 4);
    magic.resize(static_cast<std::size_t>(in.gcount()));
  }
  int rc = -1;
  try {
    if (magic.rfind("ply", 0) == 0) {
      check_ply_header(path, max_points);
      pcl::PLYReader reader;
      rc = reader.read(path, blob);
    } else {
      // Check the header, and its point count before PCL allocates for it. (PCL's own
      // readHeader reads far more than the header: 158 MB for a 146 MB file, measured.)
      check_pcd_header(path, max_points);
      pcl::PCDReader reader;
      rc = reader.read(path, blob);
    }
  } catch (const EngineError&) {
    throw;
  } catch (const std::exception& e) {
    bad_file(path, std::string("PCL could not read it: ") + e.what());
  }
  if (rc < 0) bad_file(path, "PCL could not read it (truncated, corrupt, or not a point cloud)");
  const std::int64_t n = static_cast<std::int64_t>(blob.width) * blob.height;
  if (n > max_points) {
    throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(n) + " points, over the limit");
  }
  if (static_cast<std::int64_t>(blob.data.size()) < n * static_cast<std::int64_t>(blob.point_step)) {
    bad_file(path, "it holds fewer points than its header says");
  }
}

// The levelling plane: the lower of the (up to) two largest near-horizontal planes, on an
// even sample of at most 200 k points (as accurate for a plane this large). Returns false
// when there is none holding a tenth of the points.
bool fit_level_plane(const std::vector<ScanPoint>& points, const ImportParams& p, Eigen::Vector4d* out) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f(0, 0, 1));
  seg.setEpsAngle(p.max_floor_tilt * kPi / 180.0);
  seg.setDistanceThreshold(p.floor_threshold);
  seg.setMaxIterations(p.ransac_iterations);
  std::vector<Eigen::Vector4d> planes;
  std::vector<std::size_t> sizes;
  Cloud::Ptr rest(new Cloud);
  const std::size_t stride = std::max<std::size_t>(1, points.size() / 200000);
  for (std::size_t i = 0; i < points.size(); i += stride) rest->push_back({points[i].x, points[i].y, points[i].z});
  for (int round = 0; round < 2 && rest->size() > 100; ++round) {
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::ModelCoefficients coeff;
    seg.setInputCloud(rest);
    seg.segment(*inliers, coeff);
    if (inliers->indices.size() < 100 || coeff.values.size() != 4) break;
    Eigen::Vector4d plane(coeff.values[0], coeff.values[1], coeff.values[2], coeff.values[3]);
    plane /= plane.head<3>().norm();
    if (plane[2] < 0) plane = -plane;  // normal up
    planes.push_back(plane);
    sizes.push_back(inliers->indices.size());
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(rest);
    extract.setIndices(inliers);
    extract.setNegative(true);
    Cloud::Ptr next(new Cloud);
    extract.filter(*next);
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
  *out = floor;
  return true;
}

// How level the levelled floor came out: a least-squares plane through the floor points
// near z = 0 (the levelling plane's height).
double levelled_tilt(const std::vector<Eigen::Vector3d>& floor_pts) {
  if (floor_pts.size() < 3) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : floor_pts) mean += q;
  mean /= static_cast<double>(floor_pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& q : floor_pts) cov += (q - mean) * (q - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  return std::acos(std::min(1.0, std::abs(eig.eigenvectors().col(0).z()))) * 180.0 / kPi;
}

std::string metres(double v) {
  std::ostringstream o;
  o.precision(v < 1 ? 2 : 3);
  o << v;
  return o.str();
}

GroundPreview preview_of(const GroundMap& g) {
  GroundPreview p;
  const int f = std::max(1, (std::max(g.width, g.height) + 159) / 160);
  p.cell = g.cell * f;
  p.origin[0] = g.origin_x, p.origin[1] = g.origin_y;
  p.width = (g.width + f - 1) / f, p.height = (g.height + f - 1) / f;
  p.z.assign(static_cast<std::size_t>(p.width) * p.height, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      double sum = 0;
      int n = 0;
      for (int dy = 0; dy < f; ++dy) {
        for (int dx = 0; dx < f; ++dx) {
          const int gx = x * f + dx, gy = y * f + dy;
          if (gx >= g.width || gy >= g.height) continue;
          const std::size_t i = static_cast<std::size_t>(gy) * g.width + gx;
          if (g.kind[i] == 1 || g.kind[i] == 2) sum += g.z[i], ++n;
        }
      }
      if (n > 0) p.z[static_cast<std::size_t>(y) * p.width + x] = static_cast<float>(sum / n);
    }
  }
  return p;
}

}  // namespace

ImportResult import_cloud(const std::string& path, const ImportParams& params, ImportObserver* observer,
                          const CancelToken* cancel) {
  params.validate();
  ImportResult result;
  ImportReport& report = result.report;
  Stages stages(report, observer, cancel);
  auto cancelled = [&] {
    result.status = ImportStatus::Cancelled;
    return result;
  };

  // Load. The raw scan stays in PCL's blob until the voxels have thinned it: the full
  // cloud is never held twice, which keeps the peak near the file's size.
  pcl::PCLPointCloud2::Ptr blob(new pcl::PCLPointCloud2);
  load(path, params.max_points, *blob);
  RawPoints raw;
  int offset[3] = {-1, -1, -1};
  for (const auto& f : blob->fields) {
    report.fields.push_back(f.name);
    const bool single = f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    if (f.name == "x" && single) offset[0] = static_cast<int>(f.offset);
    if (f.name == "y" && single) offset[1] = static_cast<int>(f.offset);
    if (f.name == "z" && single) offset[2] = static_cast<int>(f.offset);
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) bad_file(path, "the cloud has no float x, y, z fields");
  raw.data = blob->data.data();
  raw.count = static_cast<std::int64_t>(blob->width) * blob->height;
  raw.step = blob->point_step;
  for (int k = 0; k < 3; ++k) raw.offset[k] = static_cast<std::size_t>(offset[k]);
  if (raw.count == 0) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no points");
  if (!stages.done("load", raw.count, 0.25)) return cancelled();

  // Downsample: hashed voxels, never finer than the grid.
  const double leaf = params.voxel > 0.0 ? std::min(params.voxel, params.resolution) : params.resolution;
  if (params.voxel > params.resolution) {
    report.warnings.push_back("the voxel (" + metres(params.voxel) + " m) was coarser than the resolution; " + metres(leaf) + " m was used");
  }
  report.voxel_m = leaf;
  Box3 crop;
  for (int k = 0; k < 3; ++k) crop.lo[k] = params.crop_min[k], crop.hi[k] = params.crop_max[k];
  ThinningCounts counts;
  VoxelCloud voxels = thin_to_voxels(raw, leaf, crop, &counts);
  blob.reset();
  report.non_finite_points = counts.non_finite;
  report.out_of_range_points = counts.out_of_range;
  report.outside_crop_points = counts.outside_crop;
  if (counts.non_finite == raw.count) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no finite points (all NaN or infinite)");
  if (counts.kept == 0) throw EngineError(ErrorCode::InvalidArgument, "no points inside the crop box");
  if (voxels.points.size() == 1) {
    throw EngineError(ErrorCode::InvalidArgument, "every point of the cloud lies in one " + metres(leaf) + " m voxel: it is not a scan");
  }
  if (counts.out_of_range > 0) report.warnings.push_back(std::to_string(counts.out_of_range) + " points far outside the scan were dropped");
  if (!stages.done("downsample", static_cast<std::int64_t>(voxels.points.size()), 0.45)) return cancelled();

  report.isolated_points = drop_isolated_voxels(voxels, params.outlier_neighbours);
  if (report.isolated_points < 0) {
    report.isolated_points = 0;
    report.warnings.push_back("most points have no neighbour within a " + metres(leaf) + " m voxel: the cloud is sparser than the voxels, and no outliers were removed");
  }
  if (!stages.done("outliers", static_cast<std::int64_t>(voxels.points.size()), 0.5)) return cancelled();

  Box3 dense;
  report.stray_points = drop_strays(voxels, 2.0, params.stray_gap, params.stray_share, &dense);
  for (int k = 0; k < 3; ++k) report.dense_box[k] = dense.lo[k], report.dense_box[3 + k] = dense.hi[k];
  if (report.stray_points > 0) {
    report.warnings.push_back(std::to_string(report.stray_points) + " stray points more than " + metres(params.stray_gap) +
                              " m from the dense scan were dropped");
  }
  std::vector<ScanPoint> points = std::move(voxels.points);
  const std::vector<std::uint32_t> weights = std::move(voxels.counts);
  voxels = {};
  if (points.size() < 100) {
    throw EngineError(ErrorCode::InvalidArgument, "too few distinct points left (" + std::to_string(points.size()) +
                                                      " voxels of " + metres(leaf) + " m): not a scan of a roadway");
  }
  for (int k = 0; k < 2; ++k) {
    if (dense.hi[k] - dense.lo[k] < 1.0 && dense.hi[k + 1] - dense.lo[k + 1] < 1.0) {
      throw EngineError(ErrorCode::InvalidArgument, "the cloud spans less than a metre on two axes: not a scan of a roadway");
    }
  }
  if (!stages.done("strays", static_cast<std::int64_t>(points.size()), 0.55)) return cancelled();

  // Up: given or found, then turned to +z.
  UpAxis up = parse_up_axis(params.up);
  if (up.found) up = detect_up_axis(points, weights);
  report.up_axis = up.name();
  report.up_detected = up.found;
  turn_up(points, up);
  {
    // A roadway is wider than it is tall divided by two; a cloud that stands taller than
    // twice its narrowest span, and under 10 m across, is on its side.
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
    for (const ScanPoint& q : points) {
      const float v[3] = {q.x, q.y, q.z};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    }
    const double across = std::min(hi[0] - lo[0], hi[1] - lo[1]), tall = hi[2] - lo[2];
    if (across < 10.0 && tall > 2.0 * across) {
      throw EngineError(ErrorCode::InvalidArgument, "with " + up.name() + " up" + (up.found ? " (found)" : "") + " the cloud stands " + metres(tall) +
                                                        " m tall and only " + metres(across) +
                                                        " m across: not a roadway's floor; if its up axis is another, give it (--up x|y|z|-x|-y|-z)");
    }
  }
  if (!stages.done("up", static_cast<std::int64_t>(points.size()), 0.6)) return cancelled();

  // Level: the largest near-level plane's normal onto +z, that floor to z = 0.
  Eigen::Vector4d plane(0, 0, 1, 0);
  if (params.level_floor && !fit_level_plane(points, params, &plane)) {
    report.warnings.push_back("no one floor plane holds a tenth of the scan (grades or ramps): its frame was taken as level");
  } else if (params.level_floor) {
    for (int i = 0; i < 4; ++i) report.floor_plane[i] = plane[i];
    report.floor_tilt_deg = std::acos(std::min(1.0, std::abs(plane[2]))) * 180.0 / kPi;
    const Eigen::Matrix3d rot = Eigen::Quaterniond::FromTwoVectors(plane.head<3>(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (ScanPoint& q : points) {
      Eigen::Vector3d v = rot * Eigen::Vector3d(q.x, q.y, q.z);
      q = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z() + plane[3])};
    }
  }
  if (!stages.done("floor", static_cast<std::int64_t>(points.size()), 0.7)) return cancelled();

  // The local ground: grades, ramps and levels.
  GroundParams gp;
  gp.cell = params.ground_cell;
  gp.max_slope_deg = params.max_slope;
  gp.max_step = params.max_step;
  gp.level = params.level;
  const GroundMap ground = find_ground(points, gp);
  for (const GroundLevel& l : ground.levels) report.levels.push_back({l.floor_m2, l.z_min, l.z_max});
  report.level = ground.chosen;
  report.grade_p50_deg = ground.grade_p50_deg;
  report.grade_p95_deg = ground.grade_p95_deg;
  report.grade_max_deg = ground.grade_max_deg;
  report.steep_patches = ground.steep_patches;
  report.ground = preview_of(ground);
  if (ground.levels.size() > 1) {
    report.warnings.push_back(std::to_string(ground.levels.size()) + " levels found where floors pass over one another; level " +
                              std::to_string(ground.chosen) + " was imported (--level N for another)");
  }

  // Classify each point by its height above the floor beneath it.
  std::vector<Eigen::Vector3d> floor_pts, wall_pts, flat_floor;
  const GroundLevel& chosen = ground.levels[static_cast<std::size_t>(ground.chosen)];
  std::vector<std::uint8_t> holds(ground.z.size(), 0);  // patches holding points of this level
  for (const ScanPoint& q : points) {
    const std::int64_t at = ground.patch_of(q.x, q.y);
    if (at < 0) continue;
    const auto patch = static_cast<std::size_t>(at);
    if (q.z >= chosen.z_min - 2.0 && q.z <= chosen.z_max + 6.0) holds[patch] = 1;
    const float base = ground.z[patch];
    if (std::isnan(base)) continue;
    const double h = q.z - base;
    const Eigen::Vector3d v(q.x, q.y, q.z);
    if (std::abs(h) <= params.floor_band) {
      // Ground too steep to drive counts against the cell, as a wall does.
      if (ground.kind[patch] == 2) {
        for (int k = 0; k < params.min_wall_points; ++k) wall_pts.push_back(v);
      } else {
        floor_pts.push_back(v);
        if (ground.kind[patch] == 1 && std::abs(q.z) <= params.floor_band) flat_floor.push_back(v);
      }
    } else if (h >= params.wall_min && h <= params.wall_max) {
      wall_pts.push_back(v);
    }
  }
  points = {};
  std::int64_t held = 0, on_ground = 0;
  for (std::size_t i = 0; i < holds.size(); ++i) {
    held += holds[i];
    on_ground += holds[i] && (ground.kind[i] == 1 || ground.kind[i] == 2);
  }
  report.floor_coverage = held ? static_cast<double>(on_ground) / static_cast<double>(held) : 0.0;
  report.floor_points = static_cast<std::int64_t>(floor_pts.size());
  report.wall_points = static_cast<std::int64_t>(wall_pts.size());
  report.levelled_tilt_deg = levelled_tilt(flat_floor);
  if (report.floor_coverage < 0.25 || floor_pts.size() < 100) {
    throw EngineError(ErrorCode::InvalidArgument,
                      "no floor found covering a plausible part of the cloud: " + std::to_string(static_cast<int>(100 * report.floor_coverage)) +
                          " % of its footprint with " + report.up_axis + " up" + (up.found ? " (found)" : "") +
                          "; if the cloud's up axis is another, give it (--up x|y|z|-x|-y|-z)");
  }
  if (wall_pts.size() * 200 < floor_pts.size()) {
    throw EngineError(ErrorCode::InvalidArgument, "the cloud is one plane with nothing standing on it (no walls found): not a scan of a roadway");
  }
  // How far apart the floor's points lie, against the grid's cells.
  const double ground_area = static_cast<double>(ground.ground_patches) * ground.cell * ground.cell;
  report.point_spacing_m = std::sqrt(ground_area / static_cast<double>(floor_pts.size()));
  const double res = params.resolution;
  const double ratio = report.point_spacing_m / res;
  if (ratio > 4.0) {
    const double works = std::ceil(report.point_spacing_m / 4.0 * 100.0) / 100.0;
    throw EngineError(ErrorCode::InvalidArgument, "the floor's points lie " + metres(report.point_spacing_m) + " m apart, far coarser than a " +
                                                      metres(res) + " m grid (its walls would have gaps); use a resolution of " +
                                                      metres(works) + " m or coarser");
  }
  // A sparse cloud: each cell takes the points of the cells round it, so walls stay whole.
  report.evidence_radius_cells = ratio > 1.25 ? static_cast<int>(std::ceil(ratio - 0.25)) - 1 : 0;
  if (report.evidence_radius_cells > 0) {
    report.warnings.push_back("the points lie " + metres(report.point_spacing_m) + " m apart, more than the " + metres(res) +
                              " m cells: each cell takes the points within " + std::to_string(report.evidence_radius_cells) +
                              " cells (walls a little thicker)");
  }
  if (!stages.done("ground", report.floor_points + report.wall_points, 0.85)) return cancelled();

  // Rasterise.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto* set : {&floor_pts, &wall_pts}) {
    for (const auto& q : *set) {
      x0 = std::min(x0, q.x()), y0 = std::min(y0, q.y()), x1 = std::max(x1, q.x()), y1 = std::max(y1, q.y());
    }
  }
  const double wx = std::floor((x1 - x0) / res) + 3, wy = std::floor((y1 - y0) / res) + 3;  // one cell of margin
  if (wx * wy > static_cast<double>(params.max_cells)) {
    throw EngineError(ErrorCode::TooLarge, "a " + metres(res) + " m grid of this cloud would have " +
                                               std::to_string(static_cast<long long>(wx * wy)) + " cells, over the limit of " +
                                               std::to_string(params.max_cells));
  }
  const int w = static_cast<int>(wx), h = static_cast<int>(wy);
  const Point2 origin{x0 - res, y0 - res};
  cv::Mat floor_hits(h, w, CV_32S, cv::Scalar(0)), wall_hits(h, w, CV_32S, cv::Scalar(0));
  auto bin = [&](const Eigen::Vector3d& q, cv::Mat& m) {
    const int cx = static_cast<int>((q.x() - origin.x) / res), cy = static_cast<int>((q.y() - origin.y) / res);
    if (cx >= 0 && cy >= 0 && cx < w && cy < h) ++m.at<int>(cy, cx);
  };
  for (const auto& q : floor_pts) bin(q, floor_hits);
  for (const auto& q : wall_pts) bin(q, wall_hits);
  floor_pts = {};
  wall_pts = {};
  if (report.evidence_radius_cells > 0) {
    const int k = 2 * report.evidence_radius_cells + 1;
    cv::boxFilter(floor_hits, floor_hits, CV_32S, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
    cv::boxFilter(wall_hits, wall_hits, CV_32S, {k, k}, {-1, -1}, false, cv::BORDER_CONSTANT);
  }
  // The wall threshold follows the density: a wall through a cell (and the cells round it
  // that count for it) leaves about `expected` points in the wall band; a fifth of that
  // is a wall, less is the scatter of returns in the air of a real scan (dust, the person
  // carrying the scanner), which was seen to dot a real drift with false obstacles.
  const double spacing = std::max(report.point_spacing_m, leaf);
  const int window = 2 * report.evidence_radius_cells + 1;
  const double expected = window * (res / spacing) * ((params.wall_max - params.wall_min) / spacing);
  report.wall_threshold = std::max(params.min_wall_points, static_cast<int>(std::lround(0.2 * expected)));
  cv::Mat free_mask(h, w, CV_8U, cv::Scalar(0)), wall_mask(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_hits.at<int>(y, x) >= report.wall_threshold) wall_mask.at<std::uint8_t>(y, x) = 255;
      else if (floor_hits.at<int>(y, x) > 0) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  // Holes in the floor's points (a sparse scan pattern) inside the ground, away from its
  // edges, are floor: the ground was found there.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_mask.at<std::uint8_t>(y, x) || free_mask.at<std::uint8_t>(y, x)) continue;
      const std::int64_t at = ground.patch_of(origin.x + (x + 0.5) * res, origin.y + (y + 0.5) * res);
      if (at < 0) continue;
      const auto px = static_cast<int>(at % ground.width), py = static_cast<int>(at / ground.width);
      bool interior = px >= 1 && py >= 1 && px + 1 < ground.width && py + 1 < ground.height;
      for (int dy = -1; dy <= 1 && interior; ++dy) {
        for (int dx = -1; dx <= 1 && interior; ++dx) interior = ground.kind[static_cast<std::size_t>(py + dy) * ground.width + px + dx] == 1;
      }
      if (interior) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  // Clean-up: drop small occupied islands standing alone in free space (touching nothing
  // unknown), then close small holes in free space. On the real handheld scans the islands
  // were thin vertical returns in pairs of scan lines, 0.4-1.5 m up, strung along the
  // drift: the person carrying the scanner, seen at each step, which otherwise closed the
  // drift to the robot. What stands for longer, or is larger, is kept.
  if (params.max_speck_m2 > 0.0) {
    // Small pockets of nothing seen inside free space (the floor in the shadow of what
    // stood there) are floor: only the unknown beyond the scan counts as outside.
    {
      cv::Mat unknown = (wall_mask == 0) & (free_mask == 0), labels, stats, centroids;
      const int n = cv::connectedComponentsWithStats(unknown, labels, stats, centroids, 4, CV_32S);
      const double pocket = params.max_speck_m2 / (res * res);
      // A pocket among walls is rock, not floor: only those bordered more by free cells.
      std::vector<int> free_side(static_cast<std::size_t>(n), 0), wall_side(static_cast<std::size_t>(n), 0);
      for (int y = 1; y + 1 < h; ++y) {
        for (int x = 1; x + 1 < w; ++x) {
          const int l = labels.at<int>(y, x);
          if (l <= 0) continue;
          const int nx[4] = {x + 1, x - 1, x, x}, ny[4] = {y, y, y + 1, y - 1};
          for (int k = 0; k < 4; ++k) {
            free_side[static_cast<std::size_t>(l)] += free_mask.at<std::uint8_t>(ny[k], nx[k]) != 0;
            wall_side[static_cast<std::size_t>(l)] += wall_mask.at<std::uint8_t>(ny[k], nx[k]) != 0;
          }
        }
      }
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const int l = labels.at<int>(y, x);
          if (l <= 0 || l >= n || stats.at<int>(l, cv::CC_STAT_AREA) > pocket) continue;
          if (free_side[static_cast<std::size_t>(l)] <= wall_side[static_cast<std::size_t>(l)]) continue;
          if (stats.at<int>(l, cv::CC_STAT_LEFT) == 0 || stats.at<int>(l, cv::CC_STAT_TOP) == 0 ||
              stats.at<int>(l, cv::CC_STAT_LEFT) + stats.at<int>(l, cv::CC_STAT_WIDTH) == w ||
              stats.at<int>(l, cv::CC_STAT_TOP) + stats.at<int>(l, cv::CC_STAT_HEIGHT) == h) continue;
          free_mask.at<std::uint8_t>(y, x) = 255;
        }
      }
    }
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(wall_mask, labels, stats, centroids, 8, CV_32S);
    std::vector<bool> touches(static_cast<std::size_t>(n), false);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (wall_mask.at<std::uint8_t>(y, x) || free_mask.at<std::uint8_t>(y, x)) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx >= 0 && ny >= 0 && nx < w && ny < h) touches[static_cast<std::size_t>(labels.at<int>(ny, nx))] = true;
          }
        }
      }
    }
    // Measured on the cells before the sparse-cloud widening added round each.
    const double cells = params.max_speck_m2 / (res * res) + 4.0 * report.evidence_radius_cells * std::sqrt(params.max_speck_m2) / res;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && l < n && !touches[static_cast<std::size_t>(l)] && stats.at<int>(l, cv::CC_STAT_AREA) <= cells) {
          wall_mask.at<std::uint8_t>(y, x) = 0;
          free_mask.at<std::uint8_t>(y, x) = 255;
          ++report.speck_cells;
        }
      }
    }
  }
  if (params.close_holes > 0) {
    const int k = 2 * params.close_holes + 1;
    cv::morphologyEx(free_mask, free_mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
    free_mask.setTo(0, wall_mask);  // never over a wall
  }
  OccupancyGrid grid(w, h, res, origin, params.keep_unknown ? CellState::Unknown : CellState::Occupied, params.max_cells);
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      if (wall_mask.at<std::uint8_t>(y, x)) grid.set({x, y}, CellState::Occupied);
      else if (free_mask.at<std::uint8_t>(y, x)) grid.set({x, y}, CellState::Free);
    }
  }
  report.free_cells = grid.count(CellState::Free);
  report.occupied_cells = grid.count(CellState::Occupied);
  report.unknown_cells = grid.count(CellState::Unknown);
  stages.done("raster", report.free_cells, 1.0);
  result.grid = std::move(grid);
  return result;
}

}  // namespace drift
