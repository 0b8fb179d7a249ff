#include "engine/core/number_text.hpp"
#include "engine/grid/movingai_io.hpp"

#include <cmath>
#include <sstream>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"

namespace drift {

namespace {

constexpr std::uint64_t kMaxScenarioBytes = 64ULL * 1024 * 1024;

[[noreturn]] void bad(const std::string& what) {
  throw EngineError(ErrorCode::InvalidFormat, what);
}

std::string strip_cr(std::string s) {
  if (!s.empty() && s.back() == '\r') s.pop_back();
  return s;
}

int header_int(std::istringstream& in, const std::string& key) {
  std::string line;
  if (!std::getline(in, line)) bad(".map: missing '" + key + "' line");
  std::istringstream fields(strip_cr(line));
  std::string name;
  long long v = -1;
  if (!(fields >> name >> v) || name != key) bad(".map: expected '" + key + " N', got '" + strip_cr(line) + "'");
  if (v <= 0 || v > 1'000'000) bad(".map: " + key + " must be between 1 and 1000000");
  return static_cast<int>(v);
}

// Half a unit in the last printed digit, plus a little: how far the printed value can be
// from the true length.
double precision_of(const std::string& printed) {
  const auto dot = printed.find('.');
  if (dot == std::string::npos || printed.find_first_of("eE") != std::string::npos) return 0.5;
  const auto decimals = static_cast<int>(printed.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals);
}

}  // namespace

OccupancyGrid parse_movingai_map(const std::string& text, std::int64_t max_cells) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || strip_cr(line).rfind("type ", 0) != 0) {
    bad(".map: the first line must be 'type octile'");
  }
  const int height = header_int(in, "height");
  const int width = header_int(in, "width");
  if (!std::getline(in, line) || strip_cr(line) != "map") bad(".map: expected the line 'map'");
  require_within_cell_limit(width, height, max_cells, ".map");
  OccupancyGrid grid(width, height, 1.0, {0.0, 0.0}, CellState::Occupied, max_cells);
  for (int y = 0; y < height; ++y) {
    if (!std::getline(in, line)) {
      bad(".map: has " + std::to_string(y) + " rows, the header says " + std::to_string(height));
    }
    line = strip_cr(line);
    if (static_cast<int>(line.size()) != width) {
      bad(".map: row " + std::to_string(y) + " has " + std::to_string(line.size()) +
          " characters, the header says " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      switch (line[x]) {
        case '.': case 'G': case 'S': grid.set({x, y}, CellState::Free); break;
        case '@': case 'O': case 'T': case 'W': grid.set({x, y}, CellState::Occupied); break;
        default:
          bad(".map: unknown terrain character at row " + std::to_string(y) + ", column " + std::to_string(x));
      }
    }
  }
  grid.compact();
  return grid;
}

OccupancyGrid read_movingai_map(const std::string& path, std::int64_t max_cells) {
  return parse_movingai_map(read_file(path, static_cast<std::uint64_t>(max_cells) * 2 + 4096), max_cells);
}

std::vector<MovingAiScenario> parse_movingai_scenarios(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || strip_cr(line).rfind("version", 0) != 0) {
    bad(".scen: the first line must be 'version 1'");
  }
  std::vector<MovingAiScenario> out;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = strip_cr(line);
    if (line.empty()) continue;
    std::istringstream fields(line);
    MovingAiScenario s;
    std::string length_text;
    if (!(fields >> s.bucket >> s.map >> s.map_width >> s.map_height >> s.start.x >> s.start.y >>
          s.goal.x >> s.goal.y >> length_text)) {
      bad(".scen: line " + std::to_string(line_no) + " does not have nine fields");
    }
    const std::optional<double> length = parse_number(length_text);
    if (!length || *length < 0) bad(".scen: line " + std::to_string(line_no) + " has an invalid optimal length");
    s.optimal_length = *length;
    s.printed_precision = precision_of(length_text);
    out.push_back(s);
  }
  return out;
}

std::vector<MovingAiScenario> read_movingai_scenarios(const std::string& path) {
  return parse_movingai_scenarios(read_file(path, kMaxScenarioBytes));
}

}  // namespace drift
