#include "engine/cloud/up_axis.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unordered_map>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

constexpr double kPatch = 1.0;          // [m]
constexpr double kFacing = 0.966;       // within 15 degrees of an axis
constexpr double kFlatness = 0.01;      // smallest / middle eigenvalue of a planar patch
constexpr int kMinPatchPoints = 10;

std::int64_t cell_of(double v, double size) { return static_cast<std::int64_t>(std::floor(v / size)); }

std::uint64_t key3(std::int64_t a, std::int64_t b, std::int64_t c) {
  return (static_cast<std::uint64_t>(a & 0x1fffff) << 42) | (static_cast<std::uint64_t>(b & 0x1fffff) << 21) |
         static_cast<std::uint64_t>(c & 0x1fffff);
}

}  // namespace

std::string UpAxis::name() const { return std::string(sign > 0 ? "+" : "-") + "xyz"[axis]; }

UpAxis parse_up_axis(const std::string& text) {
  UpAxis up;
  if (text == "auto") {
    up.found = true;
    return up;
  }
  std::string t = text;
  int sign = 1;
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) {
    sign = t[0] == '-' ? -1 : 1;
    t = t.substr(1);
  }
  if (t != "x" && t != "y" && t != "z") {
    throw EngineError(ErrorCode::InvalidArgument, "import: up must be auto, x, y, z, -x, -y or -z");
  }
  up.axis = t[0] - 'x';
  up.sign = sign;
  return up;
}

UpAxis detect_up_axis(const std::vector<ScanPoint>& points, const std::vector<std::uint32_t>& weights) {
  struct Moments {
    int n = 0;
    double weight = 0;
    double s[3] = {0, 0, 0};
    double ss[6] = {0, 0, 0, 0, 0, 0};  // xx xy xz yy yz zz
  };
  std::unordered_map<std::uint64_t, Moments> patches;
  patches.reserve(points.size() / 16 + 16);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ScanPoint& q = points[i];
    Moments& m = patches[key3(cell_of(q.x, kPatch), cell_of(q.y, kPatch), cell_of(q.z, kPatch))];
    const double v[3] = {q.x, q.y, q.z};
    ++m.n;
    m.weight += i < weights.size() ? weights[i] : 1.0;
    for (int k = 0; k < 3; ++k) m.s[k] += v[k];
    m.ss[0] += v[0] * v[0], m.ss[1] += v[0] * v[1], m.ss[2] += v[0] * v[2];
    m.ss[3] += v[1] * v[1], m.ss[4] += v[1] * v[2], m.ss[5] += v[2] * v[2];
  }
  struct Facing {
    double centre[3];
    double weight;
  };
  std::vector<Facing> facing[3];
  UpAxis up;
  up.found = true;
  for (const auto& [key, m] : patches) {
    if (m.n < kMinPatchPoints) continue;
    const double n = m.n;
    const Eigen::Vector3d mean(m.s[0] / n, m.s[1] / n, m.s[2] / n);
    Eigen::Matrix3d c;
    c << m.ss[0] / n, m.ss[1] / n, m.ss[2] / n, m.ss[1] / n, m.ss[3] / n, m.ss[4] / n, m.ss[2] / n, m.ss[4] / n, m.ss[5] / n;
    c -= mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(c);
    const Eigen::Vector3d l = eig.eigenvalues();
    if (!(l[1] > 1e-4) || l[0] > kFlatness * l[1]) continue;
    const Eigen::Vector3d normal = eig.eigenvectors().col(0);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(normal[k]) >= kFacing) {
        up.votes[k] += n;
        facing[k].push_back({{mean[0], mean[1], mean[2]}, m.weight});
      }
    }
  }
  up.axis = 2;
  for (int k = 0; k < 3; ++k) {
    if (up.votes[k] > up.votes[up.axis]) up.axis = k;
  }
  // The sign: in columns along the axis holding two facing surfaces, which holds more
  // points, the lowest or the highest?
  const int a = up.axis, b = (a + 1) % 3, c = (a + 2) % 3;
  struct Column {
    double lo = 1e300, hi = -1e300;
  };
  std::unordered_map<std::uint64_t, Column> columns;
  auto column_key = [&](const Facing& f) { return key3(cell_of(f.centre[b], 2.0), cell_of(f.centre[c], 2.0), 0); };
  for (const Facing& f : facing[a]) {
    Column& col = columns[column_key(f)];
    col.lo = std::min(col.lo, f.centre[a]), col.hi = std::max(col.hi, f.centre[a]);
  }
  double low = 0, high = 0;
  for (const Facing& f : facing[a]) {
    const Column& col = columns[column_key(f)];
    if (col.hi - col.lo < 1.5) continue;
    if (f.centre[a] <= col.lo + 1.0) low += f.weight;
    if (f.centre[a] >= col.hi - 1.0) high += f.weight;
  }
  // Only clear evidence turns a cloud over: where floor and roof are scanned alike (a
  // scanner in the middle of the roadway, or the synthetic clouds within their near range)
  // the axis keeps the sign the file gave it.
  up.sign = high > 1.5 * low ? -1 : 1;
  return up;
}

void turn_up(std::vector<ScanPoint>& points, const UpAxis& up) {
  for (ScanPoint& q : points) {
    const float x = q.x, y = q.y, z = q.z;
    switch ((up.axis + 1) * up.sign) {
      case 3: break;                           // +z
      case -3: q = {x, -y, -z}; break;         // -z: half a turn about x
      case 2: q = {x, -z, y}; break;           // +y: a quarter turn about x
      case -2: q = {x, z, -y}; break;          // -y
      case 1: q = {y, z, x}; break;            // +x: the axes cycled
      case -1: q = {y, -z, -x}; break;         // -x
      default: break;
    }
  }
}

}  // namespace drift
