#include "engine/grid/map_image.hpp"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <new>

#include "engine/core/engine_error.hpp"

namespace drift {

namespace {

[[noreturn]] void bad_image(const std::string& what) { throw EngineError(ErrorCode::InvalidFormat, what); }

// ---- PGM: "P5" or "P2", width, height, maxval (whitespace and # comments between), then
// one whitespace character and the pixels (bytes for P5, decimal numbers for P2).

struct PgmHeader {
  bool text = false;
  std::int64_t width = 0, height = 0, maxval = 0;
  std::size_t data = 0;  // where the pixels start
};

bool is_pgm(const std::string& b) { return b.size() >= 2 && b[0] == 'P' && (b[1] == '5' || b[1] == '2'); }

// Skips whitespace and comments, then reads a decimal number (capped, so a long run of
// digits cannot overflow). False when there is no number.
bool header_number(const std::string& b, std::size_t& i, std::int64_t& v) {
  while (i < b.size()) {
    if (b[i] == '#') {
      while (i < b.size() && b[i] != '\n') ++i;
    } else if (std::isspace(static_cast<unsigned char>(b[i]))) {
      ++i;
    } else {
      break;
    }
  }
  if (i >= b.size() || !std::isdigit(static_cast<unsigned char>(b[i]))) return false;
  v = 0;
  while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i]))) {
    if (v < (1LL << 40)) v = v * 10 + (b[i] - '0');
    ++i;
  }
  return true;
}

bool pgm_header(const std::string& b, PgmHeader& h, bool with_maxval) {
  if (!is_pgm(b)) return false;
  h.text = b[1] == '2';
  std::size_t i = 2;
  if (!header_number(b, i, h.width) || !header_number(b, i, h.height)) return false;
  if (!with_maxval) return true;
  if (!header_number(b, i, h.maxval)) return false;
  if (i >= b.size() || !std::isspace(static_cast<unsigned char>(b[i]))) return false;
  h.data = i + 1;
  return true;
}

MapImage decode_pgm(const std::string& b) {
  PgmHeader h;
  if (!pgm_header(b, h, true)) bad_image("has a bad PGM header");
  if (h.maxval > 255) bad_image("must have 8-bit pixels (its PGM maxval is " + std::to_string(h.maxval) + ")");
  if (h.maxval == 0) bad_image("has a PGM maxval of 0");
  // Each pixel takes at least a byte of the file: a header claiming more is refused before
  // anything is allocated (each side first, as their product may overflow).
  const auto left = static_cast<std::int64_t>(b.size() - h.data);
  if (h.width == 0 || h.height == 0) bad_image("has no pixels");
  if (h.width > left || h.height > left || h.width * h.height > left) {
    bad_image("is truncated or corrupt (" + std::to_string(h.width) + " x " + std::to_string(h.height) +
              " pixels in " + std::to_string(left) + " bytes)");
  }
  MapImage img;
  img.width = static_cast<int>(h.width);
  img.height = static_cast<int>(h.height);
  const std::size_t n = static_cast<std::size_t>(h.width * h.height);
  if (!h.text) {
    img.pixels.assign(b.begin() + static_cast<std::ptrdiff_t>(h.data), b.begin() + static_cast<std::ptrdiff_t>(h.data + n));
  } else {
    img.pixels.resize(n);
    std::size_t i = h.data;
    for (std::size_t k = 0; k < n; ++k) {
      std::int64_t v = 0;
      if (!header_number(b, i, v)) bad_image("is truncated or corrupt (" + std::to_string(k) + " of " + std::to_string(n) + " pixel values)");
      if (v > h.maxval) bad_image("has a pixel value " + std::to_string(v) + " above its maxval " + std::to_string(h.maxval));
      img.pixels[k] = static_cast<std::uint8_t>(v);
    }
  }
  if (h.maxval < 255) {
    for (std::uint8_t& v : img.pixels) v = static_cast<std::uint8_t>(v * 255 / h.maxval);
  }
  return img;
}

// ---- PNG through libpng. Its errors long-jump back to the setjmp in each function below:
// no object with a destructor lives between that setjmp and its libpng calls (what the
// jump would skip), and what they fill belongs to the caller.

struct PngContext {
  const std::string* bytes = nullptr;  // read: the file, and how far it has been read
  std::size_t at = 0;
  std::string* out = nullptr;  // write: the file so far
  bool sixteen_bits = false;   // read: refused for its depth, not as corrupt
  char error[160] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* c = static_cast<PngContext*>(png_get_error_ptr(png));
  std::snprintf(c->error, sizeof c->error, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // e.g. a bad ancillary chunk, which libpng skips

void read_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* c = static_cast<PngContext*>(png_get_io_ptr(png));
  if (c->bytes->size() - c->at < length) png_error(png, "the file ends early");
  std::memcpy(data, c->bytes->data() + c->at, length);
  c->at += length;
}

void write_png_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* c = static_cast<PngContext*>(png_get_io_ptr(png));
  bool appended = true;
  try {
    c->out->append(reinterpret_cast<const char*>(data), length);
  } catch (const std::bad_alloc&) {
    appended = false;  // the jump is taken outside the handler
  }
  if (!appended) png_error(png, "out of memory");
}

void flush_png(png_structp) {}

// False with c.error set when the PNG cannot be read.
bool read_png(PngContext& c, MapImage& img) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &c, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(c.error, sizeof c.error, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &c, read_png_bytes);
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info), colour = png_get_color_type(png, info);
  if (depth == 16) {
    c.sixteen_bits = true;
    png_error(png, "16-bit pixels");
  }
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  img.width = static_cast<int>(png_get_image_width(png, info));
  img.height = static_cast<int>(png_get_image_height(png, info));
  img.channels = png_get_channels(png, info);
  const std::size_t row = png_get_rowbytes(png, info);
  if (row != static_cast<std::size_t>(img.width) * img.channels) png_error(png, "unexpected row layout");
  bool allocated = true;
  try {
    img.pixels.resize(row * static_cast<std::size_t>(img.height));
  } catch (const std::bad_alloc&) {
    allocated = false;  // the jump is taken outside the handler
  }
  if (!allocated) png_error(png, "out of memory");
  for (int pass = 0; pass < passes; ++pass) {
    for (int y = 0; y < img.height; ++y) png_read_row(png, img.pixels.data() + row * static_cast<std::size_t>(y), nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool write_png(PngContext& c, const std::uint8_t* pixels, int width, int height, int channels) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &c, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(c.error, sizeof c.error, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &c, write_png_bytes, flush_png);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Fast settings, for tiles served while a page pans: the Sub filter and zlib's fastest
  // level with run-length matching. Maps are long runs of three values.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_write_info(png, info);
  const std::size_t row = static_cast<std::size_t>(width) * channels;
  for (int y = 0; y < height; ++y) png_write_row(png, pixels + row * static_cast<std::size_t>(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool is_png(const std::string& b) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return b.size() >= 8 && std::memcmp(b.data(), signature, 8) == 0;
}

}  // namespace

bool sniff_image_size(const std::string& bytes, std::int64_t& width, std::int64_t& height) {
  if (is_png(bytes)) {
    if (bytes.size() < 24) return false;
    auto be32 = [&](std::size_t off) {
      std::int64_t v = 0;
      for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[off + i]);
      return v;
    };
    width = be32(16);
    height = be32(20);
    return true;
  }
  PgmHeader h;
  if (!pgm_header(bytes, h, false)) return false;
  width = h.width;
  height = h.height;
  return true;
}

MapImage decode_map_image(const std::string& bytes) {
  if (is_pgm(bytes)) return decode_pgm(bytes);
  if (!is_png(bytes)) bad_image("is not a PGM or PNG file");
  PngContext c;
  c.bytes = &bytes;
  MapImage img;
  if (!read_png(c, img)) {
    if (c.sixteen_bits) bad_image("must have 8-bit pixels (this PNG has 16)");
    bad_image(std::string("is truncated or corrupt (libpng: ") + c.error + ")");
  }
  return img;
}

std::string png_bytes(const std::uint8_t* pixels, int width, int height, int channels) {
  require_argument(width > 0 && height > 0 && (channels == 1 || channels == 3), "a PNG needs pixels, in 1 or 3 channels");
  std::string out;
  PngContext c;
  c.out = &out;
  if (!write_png(c, pixels, width, height, channels)) throw EngineError(ErrorCode::IoError, std::string("PNG encoding failed: ") + c.error);
  return out;
}

}  // namespace drift
