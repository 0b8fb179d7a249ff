#include "engine/core/number_text.hpp"
#include "engine/cloud/cloud_file_checks.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "engine/core/engine_error.hpp"

namespace drift {

[[noreturn]] void bad_cloud_file(const std::string& path, const std::string& why) {
  throw EngineError(ErrorCode::InvalidFormat, "'" + path + "': " + why);
}

namespace {

// Text from a file, safe to put in a message: bytes outside printable ASCII become '?'.
std::string printable(std::string s) {
  for (char& c : s) {
    if (c < 0x20 || c > 0x7e) c = '?';
  }
  return s;
}

}  // namespace

int axis_of(const std::string& field) { return field == "x" ? 0 : field == "y" ? 1 : field == "z" ? 2 : -1; }

// Checks a PCD header strictly before PCL reads the file: PCL's reader was seen to crash on
// headers with a mangled key or inconsistent sizes. Every line must be a known field; FIELDS,
// SIZE, TYPE and COUNT must agree; WIDTH x HEIGHT must equal POINTS; the data must be as
// large as the header says (for binary_compressed, the sizes in front of the stream).
// Throws EngineError(InvalidFormat) naming the problem.
CloudLayout check_pcd_header(const std::string& path, std::int64_t max_points) {
  auto bad = [&](const std::string& why) -> CloudLayout { bad_cloud_file(path, "not a valid PCD file: " + why); };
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
  CloudLayout layout;
  int found = 0;
  std::int64_t point_step = 0, numbers_before = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (sizes[i] != 1 && sizes[i] != 2 && sizes[i] != 4 && sizes[i] != 8) return bad("a SIZE must be 1, 2, 4 or 8");
    if (types[i] != "F" && types[i] != "I" && types[i] != "U") return bad("a TYPE must be F, I or U");
    if (counts[i] < 1 || counts[i] > 4096) return bad("a COUNT must be in 1..4096");
    const int axis = axis_of(fields[i]);
    if (axis >= 0 && types[i] == "F" && sizes[i] == 4 && counts[i] == 1) {
      layout.xyz[axis] = static_cast<std::size_t>(point_step);
      layout.xyz_number[axis] = static_cast<std::size_t>(numbers_before);
      found |= 1 << axis;
    }
    point_step += sizes[i] * counts[i];
    numbers_before += counts[i];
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
    layout.compressed_block = found == 7;
    layout.compressed = sizes_in_front[0];
    layout.decompressed = sizes_in_front[1];
    offset += sizeof sizes_in_front;
  }
  layout.points = points;
  layout.fields = fields;
  layout.fixed_records = data == "binary" && found == 7;
  layout.text_lines = data == "ascii" && found == 7;
  layout.numbers = static_cast<std::size_t>(numbers_before);
  layout.data_offset = offset;
  layout.step = static_cast<std::size_t>(point_step);
  return layout;
}

// The PLY header, checked before PCL's reader allocates for it: element counts must be
// numbers >= 0 within the point limit and the file long enough to hold them (a count of -6
// made PCL allocate 32 GB, found by fuzz_cloud_import).
CloudLayout check_ply_header(const std::string& path, std::int64_t max_points) {
  auto bad = [&](const std::string& why) { bad_cloud_file(path, "not a valid PLY file: " + why); };
  std::ifstream in(path, std::ios::binary);
  std::string line, format;
  std::uint64_t offset = 0;
  struct Element {
    std::string name;
    std::int64_t count = 0;
    std::int64_t bytes = 0;  // fixed bytes an item; -1: it has a list
    int xyz[3] = {-1, -1, -1};  // offsets of float x, y, z in an item
    int xyz_number[3] = {-1, -1, -1};  // their places among its properties
    std::vector<std::string> properties;
  };
  std::vector<Element> elements;
  bool ended = false;
  for (int n = 0; n < 256 && std::getline(in, line); ++n) {
    offset += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream f(line);
    std::string key, word, name;
    f >> key;
    if (key == "format") {
      f >> format;
    } else if (key == "element") {
      f >> name >> word;
      if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
        bad("an element count must be a number >= 0");
      const std::int64_t count = parse_integer(word).value_or(0);  // 18 digits at most: it fits
      if (count > max_points) {
        throw EngineError(ErrorCode::TooLarge, "'" + path + "' holds " + std::to_string(count) +
                                                   " elements, over the limit of " + std::to_string(max_points));
      }
      Element e;
      e.name = name;
      e.count = count;
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) bad("a property before any element");
      f >> word >> name;
      std::int64_t bytes = 0;
      if (word == "list") bytes = -1;
      else if (word == "char" || word == "uchar" || word == "int8" || word == "uint8") bytes = 1;
      else if (word == "short" || word == "ushort" || word == "int16" || word == "uint16") bytes = 2;
      else if (word == "int" || word == "uint" || word == "float" || word == "int32" || word == "uint32" || word == "float32") bytes = 4;
      else if (word == "double" || word == "float64") bytes = 8;
      else bad("unknown property type '" + printable(word.substr(0, 16)) + "'");
      Element& e = elements.back();
      e.properties.push_back(name);
      const int axis = axis_of(name);
      if (axis >= 0 && e.bytes >= 0 && (word == "float" || word == "float32")) {
        e.xyz[axis] = static_cast<int>(e.bytes);
        e.xyz_number[axis] = static_cast<int>(e.properties.size()) - 1;
      }
      e.bytes = (bytes < 0 || e.bytes < 0) ? -1 : e.bytes + bytes;
    } else if (key == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) bad("no end_header line");
  const bool binary = format.rfind("binary", 0) == 0;
  std::int64_t need = 0;  // the least the body can hold: fixed sizes, or a byte (binary) or two (ascii) an item
  for (const Element& e : elements) need += e.count * (binary ? std::max<std::int64_t>(1, e.bytes) : 2);
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  if (file_size < offset || file_size - offset < static_cast<std::uint64_t>(need)) bad("it holds fewer elements than its header says");
  // The vertices are fixed records (in binary) or lines of as many numbers as they have
  // properties (in ASCII) when they and every element before them have no list.
  CloudLayout layout;
  std::uint64_t before = 0;
  std::int64_t lines_before = 0;
  for (const Element& e : elements) {
    if (e.name != "vertex") {
      if (e.bytes < 0) break;
      before += static_cast<std::uint64_t>(e.count * e.bytes);
      lines_before += e.count;
      continue;
    }
    layout.points = e.count;
    layout.fields = e.properties;
    const bool xyz = e.bytes > 0 && e.xyz[0] >= 0 && e.xyz[1] >= 0 && e.xyz[2] >= 0;
    layout.fixed_records = (format == "binary_little_endian" || format == "binary_big_endian") && xyz;
    layout.big_endian = format == "binary_big_endian";
    layout.text_lines = format == "ascii" && xyz;
    layout.lines_before = lines_before;
    layout.numbers = e.properties.size();
    for (int k = 0; k < 3; ++k) layout.xyz_number[k] = static_cast<std::size_t>(std::max(0, e.xyz_number[k]));
    layout.data_offset = offset + (layout.text_lines ? 0 : before);
    layout.step = static_cast<std::size_t>(std::max<std::int64_t>(0, e.bytes));
    for (int k = 0; k < 3; ++k) layout.xyz[k] = static_cast<std::size_t>(std::max(0, e.xyz[k]));
    break;
  }
  return layout;
}

}  // namespace drift
