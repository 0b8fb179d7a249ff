#pragma once
// The image files a map comes in and goes out as: PGM (P5 binary, P2 text) and PNG, 8 bits
// a channel. PNG through libpng; PGM is a header and the bytes. Not OpenCV's imgcodecs: it
// brings GDAL, GDCM and a hundred more libraries that cost each process start 110 ms in the
// dynamic loader (README, the test command).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace drift {

// Decoded pixels, row 0 at the top; channels 1 (grey), 2 (grey, alpha), 3 (RGB) or 4 (RGBA).
struct MapImage {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;  // width * height * channels
};

// The width and height a PNG's IHDR or a PGM header claims, read before anything is
// decoded, so that an image claiming a huge size is refused without allocating it. False
// when the bytes are neither.
bool sniff_image_size(const std::string& bytes, std::int64_t& width, std::int64_t& height);
// The same from the first 4 KB of a file: false when it cannot be read or is neither.
bool sniff_image_file_size(const std::string& path, std::int64_t& width, std::int64_t& height);

// Decodes a PGM or PNG. A palette image comes as RGB, a grey one under 8 bits is scaled to
// 8, and so is a PGM's maxval under 255 (as SDL_image, which map_server reads with, does).
// 16-bit images, bad headers and truncated or corrupt data throw EngineError InvalidFormat.
MapImage decode_map_image(const std::string& bytes);

// An image file read a row at a time, for maps too large to hold whole (an upload of a
// whole-mine level): a binary PGM (P5) or a non-interlaced PNG, decoded as decode_map_image
// does. Throws EngineError: NotFound when the file cannot be opened; InvalidFormat for a bad
// header, 16 bits, a text PGM or an interlaced PNG (which need the whole image), and, from
// read_row, for data that ends early or is corrupt.
class MapImageRows {
 public:
  explicit MapImageRows(const std::string& path);
  ~MapImageRows();
  MapImageRows(const MapImageRows&) = delete;
  MapImageRows& operator=(const MapImageRows&) = delete;
  int width() const;
  int height() const;
  int channels() const;
  // The next row, from row 0 (the top): width() * channels() bytes into out.
  void read_row(std::uint8_t* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// PNG bytes of 8-bit pixels, row-major, row 0 at the top: channels 1 (grey) or 3 (RGB).
std::string png_bytes(const std::uint8_t* pixels, int width, int height, int channels = 1);

}  // namespace drift
