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

// What libpng's callbacks share with the code that called libpng (outside the anonymous
// namespace, as MapImageRows::Impl holds one).
struct PngContext {
  const std::string* bytes = nullptr;  // read: the file, and how far it has been read
  std::size_t at = 0;
  std::string* out = nullptr;  // write: the file so far
  bool sixteen_bits = false;   // read: refused for its depth, not as corrupt
  char error[160] = {};
};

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

// A PGM's values under a maxval below 255 stretched to 8 bits, as SDL_image does.
void scale_to_8_bits(std::uint8_t* v, std::size_t n, int maxval) {
  if (maxval >= 255) return;
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(v[i] * 255 / maxval);
}

// What a PGM header must hold for either reader: 8-bit values, a maxval, pixels.
void check_pgm_header(const PgmHeader& h) {
  if (h.maxval > 255) bad_image("must have 8-bit pixels (its PGM maxval is " + std::to_string(h.maxval) + ")");
  if (h.maxval == 0) bad_image("has a PGM maxval of 0");
  if (h.width == 0 || h.height == 0) bad_image("has no pixels");
}

MapImage decode_pgm(const std::string& b) {
  PgmHeader h;
  if (!pgm_header(b, h, true)) bad_image("has a bad PGM header");
  check_pgm_header(h);
  // Each pixel takes at least a byte of the file: a header claiming more is refused before
  // anything is allocated (each side first, as their product may overflow).
  const auto left = static_cast<std::int64_t>(b.size() - h.data);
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
  scale_to_8_bits(img.pixels.data(), img.pixels.size(), static_cast<int>(h.maxval));
  return img;
}

// ---- PNG through libpng. Its errors long-jump back to the setjmp in each function below:
// no object with a destructor lives between that setjmp and its libpng calls (what the
// jump would skip), and what they fill belongs to the caller.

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

// Reads the header and sets the transformations: 8-bit channels, a palette as RGB. Fills
// img's size and channels; returns the interlace passes. Called under the caller's setjmp.
int read_png_header(png_structp png, png_infop info, PngContext& c, MapImage& img) {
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
  if (png_get_rowbytes(png, info) != static_cast<std::size_t>(img.width) * img.channels) png_error(png, "unexpected row layout");
  return passes;
}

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
  const int passes = read_png_header(png, info, c, img);
  const std::size_t row = static_cast<std::size_t>(img.width) * img.channels;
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

// Why libpng gave up: 16 bits (refused for its depth), or corrupt data.
[[noreturn]] void bad_png(const PngContext& c) {
  if (c.sixteen_bits) bad_image("must have 8-bit pixels (this PNG has 16)");
  bad_image(std::string("is truncated or corrupt (libpng: ") + c.error + ")");
}

// A file's first 4 KB, where a PNG's signature and size or a PGM's header lie (comments may
// make a PGM's long), the file left at its start.
std::string file_head(std::FILE* f) {
  std::string head(4096, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::rewind(f);
  return head;
}

void read_png_file(png_structp png, png_bytep data, png_size_t length) {
  if (std::fread(data, 1, length, static_cast<std::FILE*>(png_get_io_ptr(png))) != length) png_error(png, "the file ends early");
}

}  // namespace

struct MapImageRows::Impl {
  std::FILE* file = nullptr;
  bool png = false;
  int maxval = 255;  // a PGM's
  MapImage shape;    // the size and channels; no pixels
  PngContext c;
  png_structp reader = nullptr;
  png_infop info = nullptr;
  bool interlaced = false;  // refused: it needs the whole image
  int rows_read = 0;
  ~Impl() {
    if (reader) png_destroy_read_struct(&reader, &info, nullptr);
    if (file) std::fclose(file);
  }
  // Each libpng call under its own setjmp; nothing with a destructor in between.
  bool start_png() {
    reader = png_create_read_struct(PNG_LIBPNG_VER_STRING, &c, on_png_error, on_png_warning);
    info = reader ? png_create_info_struct(reader) : nullptr;
    if (info == nullptr) {
      std::snprintf(c.error, sizeof c.error, "out of memory");
      return false;
    }
    if (setjmp(png_jmpbuf(reader))) return false;
    png_set_read_fn(reader, file, read_png_file);
    interlaced = read_png_header(reader, info, c, shape) != 1;
    return !interlaced;
  }
  bool png_row(std::uint8_t* out) {
    if (setjmp(png_jmpbuf(reader))) return false;
    png_read_row(reader, out, nullptr);
    return true;
  }
};

MapImageRows::MapImageRows(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.file = std::fopen(path.c_str(), "rb");
  if (m.file == nullptr) throw EngineError(ErrorCode::NotFound, "cannot open '" + path + "'");
  const std::string head = file_head(m.file);
  if (is_png(head)) {
    m.png = true;
    if (!m.start_png()) {
      if (m.interlaced) bad_image("is an interlaced PNG, which cannot be read a row at a time: save it without interlacing");
      bad_png(m.c);
    }
    return;
  }
  PgmHeader h;
  if (!is_pgm(head)) bad_image("is not a PGM or PNG file");
  if (!pgm_header(head, h, true)) bad_image("has a bad PGM header (or one over 4 KB)");
  if (h.text) bad_image("is a text PGM (P2), which cannot be read a row at a time: save it as binary (P5)");
  check_pgm_header(h);
  if (h.width > (1 << 30) || h.height > (1 << 30)) bad_image("is larger than 2^30 pixels a side");
  m.maxval = static_cast<int>(h.maxval);
  m.shape.width = static_cast<int>(h.width);
  m.shape.height = static_cast<int>(h.height);
  std::fseek(m.file, static_cast<long>(h.data), SEEK_SET);
}

MapImageRows::~MapImageRows() = default;
int MapImageRows::width() const { return impl_->shape.width; }
int MapImageRows::height() const { return impl_->shape.height; }
int MapImageRows::channels() const { return impl_->shape.channels; }

void MapImageRows::read_row(std::uint8_t* out) {
  Impl& m = *impl_;
  require_argument(m.rows_read < m.shape.height, "an image has no rows past its last");
  const std::size_t n = static_cast<std::size_t>(m.shape.width) * m.shape.channels;
  if (m.png) {
    if (!m.png_row(out)) bad_png(m.c);
  } else {
    if (std::fread(out, 1, n, m.file) != n) {
      bad_image("is truncated (row " + std::to_string(m.rows_read) + " of " + std::to_string(m.shape.height) + ")");
    }
    scale_to_8_bits(out, n, m.maxval);
  }
  ++m.rows_read;
}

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

bool sniff_image_file_size(const std::string& path, std::int64_t& width, std::int64_t& height) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  const std::string head = file_head(f);
  std::fclose(f);
  return sniff_image_size(head, width, height);
}

MapImage decode_map_image(const std::string& bytes) {
  if (is_pgm(bytes)) return decode_pgm(bytes);
  if (!is_png(bytes)) bad_image("is not a PGM or PNG file");
  PngContext c;
  c.bytes = &bytes;
  MapImage img;
  if (!read_png(c, img)) {
    bad_png(c);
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
