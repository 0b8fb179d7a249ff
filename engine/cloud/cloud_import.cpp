#include "engine/cloud/cloud_import.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/common/common.h>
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

// The floor: the lower of the (up to) two largest near-horizontal planes.
Eigen::Vector4d fit_floor(const Cloud::Ptr& cloud, const ImportParams& p, double* tilt_deg) {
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
  // RANSAC on an even sample of at most 200 k points: as accurate for a plane this large,
  // and the refit below uses every floor point.
  Cloud::Ptr rest(new Cloud);
  const std::size_t stride = std::max<std::size_t>(1, cloud->size() / 200000);
  for (std::size_t i = 0; i < cloud->size(); i += stride) rest->push_back(cloud->points[i]);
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
  if (planes.empty()) {
    throw EngineError(ErrorCode::InvalidArgument, "no floor found: no near-horizontal plane in the cloud");
  }
  Eigen::Vector4d floor = planes[0];
  // The second plane counts as the roof only when it is parallel and comparable in size;
  // then the floor is whichever lies below the other.
  if (planes.size() == 2 && sizes[1] * 4 > sizes[0] && planes[0].head<3>().dot(planes[1].head<3>()) > 0.99) {
    // Height of plane 1 above plane 0, measured at a point of plane 1.
    const Eigen::Vector3d on1 = -planes[1][3] * planes[1].head<3>();
    const double above = planes[0].head<3>().dot(on1) + planes[0][3];
    if (above < 0) floor = planes[1];
  }
  *tilt_deg = std::acos(std::min(1.0, std::abs(floor[2]))) * 180.0 / kPi;
  return floor;
}

// Outlier removal on the downsampled cloud: a point is kept when at least `needed` other
// voxels of its 3 x 3 x 3 neighbourhood hold points, tested in a bitmap of the voxels.
// PCL's StatisticalOutlierRemoval (k = 16) took 14.3 s on the 2.0 M points left of a
// 10 M-point scan here, this takes 0.2 s and drops the same scattered points; it is a radius
// outlier removal with the radius one voxel. Clouds too wide for the bitmap (over 2^31
// voxels) use PCL's RadiusOutlierRemoval instead.
void remove_isolated(Cloud& cloud, double leaf, int needed) {
  if (cloud.empty()) return;
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(cloud, lo, hi);
  const double nx = std::floor((hi[0] - lo[0]) / leaf) + 3, ny = std::floor((hi[1] - lo[1]) / leaf) + 3,
               nz = std::floor((hi[2] - lo[2]) / leaf) + 3;
  if (nx * ny * nz > 2147483648.0) {
    pcl::RadiusOutlierRemoval<pcl::PointXYZ> ror;
    ror.setRadiusSearch(1.5 * leaf);
    ror.setMinNeighborsInRadius(needed);
    Cloud::Ptr in(new Cloud(cloud));
    ror.setInputCloud(in);
    ror.filter(cloud);
    return;
  }
  const auto sx = static_cast<std::int64_t>(nx), sy = static_cast<std::int64_t>(ny);
  auto index = [&](const pcl::PointXYZ& q) {
    const auto x = static_cast<std::int64_t>((q.x - lo[0]) / leaf) + 1, y = static_cast<std::int64_t>((q.y - lo[1]) / leaf) + 1,
               z = static_cast<std::int64_t>((q.z - lo[2]) / leaf) + 1;
    return (z * sy + y) * sx + x;
  };
  std::vector<bool> occupied(static_cast<std::size_t>(nx * ny * nz), false);
  for (const auto& q : cloud.points) occupied[static_cast<std::size_t>(index(q))] = true;
  auto& v = cloud.points;
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](const pcl::PointXYZ& q) {
                           const std::int64_t c = index(q);
                           int found = 0;
                           for (std::int64_t dz = -1; dz <= 1; ++dz) {
                             for (std::int64_t dy = -1; dy <= 1; ++dy) {
                               for (std::int64_t dx = -1; dx <= 1; ++dx) {
                                 if ((dx || dy || dz) && occupied[static_cast<std::size_t>(c + (dz * sy + dy) * sx + dx)]) ++found;
                               }
                             }
                           }
                           return found < needed;
                         }),
          v.end());
  cloud.width = static_cast<std::uint32_t>(v.size());
  cloud.height = 1;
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

  // Load. The raw scan stays in PCL's blob until the voxel grid has thinned it: the full
  // cloud is never held twice (blob and points), which keeps the peak near the file's size.
  pcl::PCLPointCloud2::Ptr blob(new pcl::PCLPointCloud2);
  load(path, params.max_points, *blob);
  int offset[3] = {-1, -1, -1};
  for (const auto& f : blob->fields) {
    report.fields.push_back(f.name);
    const bool single = f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    if (f.name == "x" && single) offset[0] = static_cast<int>(f.offset);
    if (f.name == "y" && single) offset[1] = static_cast<int>(f.offset);
    if (f.name == "z" && single) offset[2] = static_cast<int>(f.offset);
  }
  if (offset[0] < 0 || offset[1] < 0 || offset[2] < 0) bad_file(path, "the cloud has no float x, y, z fields");
  const std::int64_t loaded = static_cast<std::int64_t>(blob->width) * blob->height;
  if (loaded == 0) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no points");
  if (!stages.done("load", loaded, 0.25)) return cancelled();

  // Count the finite points and their extent, straight from the blob.
  std::int64_t finite = 0;
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  float hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (std::int64_t i = 0; i < loaded; ++i) {
    const std::uint8_t* pt = blob->data.data() + i * blob->point_step;
    float v[3];
    for (int k = 0; k < 3; ++k) std::memcpy(&v[k], pt + offset[k], sizeof(float));
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
    ++finite;
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  }
  if (finite == 0) throw EngineError(ErrorCode::InvalidArgument, "the cloud holds no finite points (all NaN or infinite)");
  blob->is_dense = finite == loaded;  // PCL's filters then skip the non-finite ones
  if (!stages.done("finite", finite, 0.3)) return cancelled();

  // Crop, only when a box was given.
  const bool cropping = params.crop_min[0] > -1e6 || params.crop_min[1] > -1e6 || params.crop_min[2] > -1e6 ||
                        params.crop_max[0] < 1e6 || params.crop_max[1] < 1e6 || params.crop_max[2] < 1e6;
  if (cropping) {
    pcl::CropBox<pcl::PCLPointCloud2> crop;
    crop.setMin(Eigen::Vector4f(static_cast<float>(params.crop_min[0]), static_cast<float>(params.crop_min[1]),
                                static_cast<float>(params.crop_min[2]), 1.0f));
    crop.setMax(Eigen::Vector4f(static_cast<float>(params.crop_max[0]), static_cast<float>(params.crop_max[1]),
                                static_cast<float>(params.crop_max[2]), 1.0f));
    crop.setInputCloud(blob);
    pcl::PCLPointCloud2::Ptr out(new pcl::PCLPointCloud2);
    crop.filter(*out);
    blob = out;
    for (int k = 0; k < 3; ++k) lo[k] = std::max(lo[k], static_cast<float>(params.crop_min[k])), hi[k] = std::min(hi[k], static_cast<float>(params.crop_max[k]));
  }
  const std::int64_t cropped = static_cast<std::int64_t>(blob->width) * blob->height;
  if (cropped == 0) throw EngineError(ErrorCode::InvalidArgument, "no points inside the crop box");
  if (!stages.done("crop", cropping ? cropped : finite, 0.35)) return cancelled();

  // Downsample. VoxelGrid indexes voxels with 32 bits; refuse a leaf too fine for the extent.
  Cloud::Ptr cloud(new Cloud);
  if (params.voxel > 0.0) {
    const double voxels = (std::floor((hi[0] - lo[0]) / params.voxel) + 1) * (std::floor((hi[1] - lo[1]) / params.voxel) + 1) *
                          (std::floor((hi[2] - lo[2]) / params.voxel) + 1);
    if (voxels > 2.0e9) {
      throw EngineError(ErrorCode::TooLarge, "the cloud spans too much for a " + std::to_string(params.voxel) +
                                                 " m voxel grid; use a larger voxel or crop it");
    }
    pcl::VoxelGrid<pcl::PCLPointCloud2> voxel;
    const auto leaf = static_cast<float>(params.voxel);
    voxel.setLeafSize(leaf, leaf, leaf);
    voxel.setInputCloud(blob);
    pcl::PCLPointCloud2 thinned;
    voxel.filter(thinned);
    blob.reset();
    pcl::fromPCLPointCloud2(thinned, *cloud);
  } else {
    pcl::fromPCLPointCloud2(*blob, *cloud);
    blob.reset();
  }
  // Non-finite points may remain when nothing was downsampled.
  cloud->points.erase(std::remove_if(cloud->points.begin(), cloud->points.end(),
                                     [](const pcl::PointXYZ& q) {
                                       return !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z);
                                     }),
                      cloud->points.end());
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  if (!stages.done("downsample", static_cast<std::int64_t>(cloud->size()), 0.55)) return cancelled();

  if (params.outlier_neighbours > 0) remove_isolated(*cloud, params.voxel > 0.0 ? params.voxel : params.resolution, params.outlier_neighbours);
  if (cloud->size() < 100) throw EngineError(ErrorCode::InvalidArgument, "too few points left to find a floor");
  if (!stages.done("outliers", static_cast<std::int64_t>(cloud->size()), 0.75)) return cancelled();

  // Level: rotate the floor's normal onto +z and lift the floor to z = 0.
  const Eigen::Vector4d floor = fit_floor(cloud, params, &report.floor_tilt_deg);
  for (int i = 0; i < 4; ++i) report.floor_plane[i] = floor[i];
  const Eigen::Quaterniond to_up = Eigen::Quaterniond::FromTwoVectors(floor.head<3>(), Eigen::Vector3d::UnitZ());
  const Eigen::Matrix3d rot = to_up.toRotationMatrix();
  const double lift = floor[3];  // a point on the floor has n.p = -d; after rotation z = -d
  std::vector<Eigen::Vector3d> floor_pts, wall_pts;
  for (const auto& pt : cloud->points) {
    Eigen::Vector3d q = rot * Eigen::Vector3d(pt.x, pt.y, pt.z);
    q.z() += lift;
    if (std::abs(q.z()) <= params.floor_band) floor_pts.push_back(q);
    else if (q.z() >= params.wall_min && q.z() <= params.wall_max) wall_pts.push_back(q);
  }
  cloud.reset();
  report.floor_points = static_cast<std::int64_t>(floor_pts.size());
  report.wall_points = static_cast<std::int64_t>(wall_pts.size());
  if (floor_pts.size() < 100) throw EngineError(ErrorCode::InvalidArgument, "no floor found: too few floor points after levelling");
  // The levelled floor, fitted again by least squares: how level it came out.
  {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& q : floor_pts) mean += q;
    mean /= static_cast<double>(floor_pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& q : floor_pts) cov += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d normal = eig.eigenvectors().col(0);
    report.levelled_tilt_deg = std::acos(std::min(1.0, std::abs(normal.z()))) * 180.0 / kPi;
  }
  if (!stages.done("floor", report.floor_points + report.wall_points, 0.85)) return cancelled();

  // Rasterise.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto* set : {&floor_pts, &wall_pts}) {
    for (const auto& q : *set) {
      x0 = std::min(x0, q.x()), y0 = std::min(y0, q.y()), x1 = std::max(x1, q.x()), y1 = std::max(y1, q.y());
    }
  }
  const double res = params.resolution;
  const double wx = std::floor((x1 - x0) / res) + 3, wy = std::floor((y1 - y0) / res) + 3;  // one cell of margin
  if (wx * wy > static_cast<double>(params.max_cells)) {
    throw EngineError(ErrorCode::TooLarge, "a " + std::to_string(res) + " m grid of this cloud would have " +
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
  cv::Mat free_mask(h, w, CV_8U, cv::Scalar(0)), wall_mask(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (wall_hits.at<int>(y, x) >= params.min_wall_points) wall_mask.at<std::uint8_t>(y, x) = 255;
      else if (floor_hits.at<int>(y, x) > 0) free_mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  // Clean-up: drop tiny occupied specks surrounded by floor, close small holes in free space.
  if (params.max_speck_cells > 0) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(wall_mask, labels, stats, centroids, 8, CV_32S);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && l < n && stats.at<int>(l, cv::CC_STAT_AREA) <= params.max_speck_cells) {
          wall_mask.at<std::uint8_t>(y, x) = 0;
          free_mask.at<std::uint8_t>(y, x) = 255;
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
