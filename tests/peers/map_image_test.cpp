// Drift's map image codecs (libpng, and its own PGM reader) held to OpenCV's imgcodecs: the
// same pixels from the same files, both ways; where they differ (a PGM maxval under 255 in
// binary), map_server's rule (SDL_image scales to 0-255) is what Drift keeps.
#include "engine/grid/map_image.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <png.h>
#include <string>
#include <vector>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"
#include "tests/support/scoped_dir.hpp"

namespace drift {
namespace {

std::string encoded_by_opencv(const cv::Mat& m, const std::vector<int>& options = {}) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(".png", m, bytes, options));
  return std::string(bytes.begin(), bytes.end());
}

cv::Mat decoded_by_opencv(const std::string& bytes) {
  return cv::imdecode(std::vector<std::uint8_t>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
}

// Ours as a Mat in OpenCV's channel order (BGR), to compare with what imdecode gives.
cv::Mat as_mat(const MapImage& img) {
  cv::Mat m(img.height, img.width, CV_8UC(img.channels), const_cast<std::uint8_t*>(img.pixels.data()));
  cv::Mat bgr = m.clone();
  if (img.channels == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  if (img.channels == 4) cv::cvtColor(m, bgr, cv::COLOR_RGBA2BGRA);
  return bgr;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return cv::norm(a, b, cv::NORM_INF) == 0;
}

cv::Mat noise(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

// What OpenCV does not write: an interlaced (Adam7) PNG and a palette PNG, written with
// libpng's own writer. A palette image's pixels are indices into a grey-and-colour palette.
std::string written_by_libpng(const cv::Mat& grey, bool interlaced, bool palette) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::string out;
  png_set_write_fn(png, &out, [](png_structp p, png_bytep data, png_size_t n) {
    static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
  }, nullptr);
  png_set_IHDR(png, info, grey.cols, grey.rows, 8, palette ? PNG_COLOR_TYPE_PALETTE : PNG_COLOR_TYPE_GRAY,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> colours(256);
  for (int i = 0; i < 256; ++i) colours[i] = {static_cast<png_byte>(i), static_cast<png_byte>(255 - i), static_cast<png_byte>(i / 2)};
  if (palette) png_set_PLTE(png, info, colours.data(), 256);
  std::vector<png_bytep> rows(static_cast<std::size_t>(grey.rows));
  for (int y = 0; y < grey.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(grey.ptr<std::uint8_t>(y));
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

ErrorCode decode_error(const std::string& bytes) {
  try {
    (void)decode_map_image(bytes);
  } catch (const EngineError& e) {
    return e.code();
  }
  ADD_FAILURE() << "decoded";
  return ErrorCode::IoError;
}

TEST(MapImage, ReadsOpenCvsPngsAsOpenCvDoes) {
  const cv::Mat grey = noise(37, 53, CV_8UC1, 1), bgr = noise(20, 31, CV_8UC3, 2), bgra = noise(9, 40, CV_8UC4, 3);
  const cv::Mat bilevel = grey > 128;
  struct Case {
    const char* name;
    std::string png;
  } cases[] = {
      {"grey", encoded_by_opencv(grey)},
      {"grey, best compression", encoded_by_opencv(grey, {cv::IMWRITE_PNG_COMPRESSION, 9})},
      {"colour", encoded_by_opencv(bgr)},
      {"colour with alpha", encoded_by_opencv(bgra)},
      {"one bit a pixel", encoded_by_opencv(bilevel, {cv::IMWRITE_PNG_BILEVEL, 1})},
  };
  for (const Case& c : cases) {
    const MapImage ours = decode_map_image(c.png);
    EXPECT_TRUE(same(as_mat(ours), decoded_by_opencv(c.png))) << c.name;
  }
  // Interlaced and palette files, which OpenCV reads but does not write.
  const cv::Mat odd = noise(23, 29, CV_8UC1, 7);
  for (const auto& [interlaced, palette] : {std::pair{true, false}, {false, true}, {true, true}}) {
    const std::string png = written_by_libpng(odd, interlaced, palette);
    const MapImage ours = decode_map_image(png);
    EXPECT_EQ(ours.channels, palette ? 3 : 1);
    EXPECT_TRUE(same(as_mat(ours), decoded_by_opencv(png))) << "interlaced " << interlaced << ", palette " << palette;
  }
}

TEST(MapImage, WritesPngsOpenCvReadsBack) {
  const cv::Mat grey = noise(301, 257, CV_8UC1, 4);
  EXPECT_TRUE(same(decoded_by_opencv(png_bytes(grey.data, grey.cols, grey.rows, 1)), grey));
  const cv::Mat rgb = noise(64, 65, CV_8UC3, 5);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  EXPECT_TRUE(same(decoded_by_opencv(png_bytes(rgb.data, rgb.cols, rgb.rows, 3)), bgr));
  // A map's runs compress as OpenCV's fast default does, within a few per cent.
  cv::Mat map(500, 800, CV_8UC1, cv::Scalar(0));
  cv::rectangle(map, {40, 100}, {760, 130}, cv::Scalar(254), cv::FILLED);
  cv::rectangle(map, {0, 400}, {300, 499}, cv::Scalar(205), cv::FILLED);
  const double ours = static_cast<double>(png_bytes(map.data, map.cols, map.rows).size());
  EXPECT_LT(ours, 1.1 * static_cast<double>(encoded_by_opencv(map).size()));
  EXPECT_THROW((void)png_bytes(map.data, 0, 10), EngineError);
  EXPECT_THROW((void)png_bytes(map.data, 10, 10, 2), EngineError);
}

TEST(MapImage, ReadsPgmsAsOpenCvDoesAndScalesAsMapServerDoes) {
  const std::string raw("\x00\x32\x64\x20\xfe\xcd", 6);
  // Binary and text at maxval 255: the bytes and the numbers themselves.
  for (const std::string& pgm : {"P5\n3 2\n255\n" + raw, std::string("P5 3 2 255 ") + raw,
                                 std::string("P5\n# a comment\n3 2\n# another\n255\n") + raw,
                                 std::string("P2\n3 2\n255\n0 50 100\n32 254 205\n")}) {
    const MapImage ours = decode_map_image(pgm);
    EXPECT_TRUE(same(as_mat(ours), decoded_by_opencv(pgm))) << pgm;
  }
  // Text at maxval 100: both scale to 0-255, truncating.
  const std::string text = "P2\n4 1\n100\n0 50 100 32\n";
  EXPECT_TRUE(same(as_mat(decode_map_image(text)), decoded_by_opencv(text)));
  EXPECT_EQ(decode_map_image(text).pixels, (std::vector<std::uint8_t>{0, 127, 255, 81}));
  // Binary at maxval 100: OpenCV keeps the bytes, SDL_image (map_server) scales them as text.
  const MapImage binary = decode_map_image(std::string("P5\n4 1\n100\n") + std::string("\x00\x32\x64\x20", 4));
  EXPECT_EQ(binary.pixels, (std::vector<std::uint8_t>{0, 127, 255, 81}));
}

TEST(MapImage, RefusesWhatOpenCvCannotReadAndSixteenBits) {
  const cv::Mat grey = noise(40, 40, CV_8UC1, 6);
  const std::string png = encoded_by_opencv(grey);
  std::vector<std::string> bad = {
      png.substr(0, png.size() / 2),                        // cut in the image data
      png.substr(0, 40),                                    // cut in the header
      std::string("P5\n4 4\n255\n") + std::string(7, 'x'),  // too few pixel bytes
      "P2\n2 2\n255\n1 2 3\n",                             // too few numbers
  };
  std::string flipped = png;
  flipped[png.size() / 2] = static_cast<char>(flipped[png.size() / 2] ^ 0x55);  // a bad CRC
  bad.push_back(flipped);
  for (const std::string& b : bad) {
    EXPECT_TRUE(decoded_by_opencv(b).empty()) << "OpenCV read it";
    EXPECT_EQ(decode_error(b), ErrorCode::InvalidFormat);
  }
  // What OpenCV reads and a map must not be: 16 bits, a PGM value above maxval, maxval 0.
  const cv::Mat deep(8, 8, CV_16UC1, cv::Scalar(1000));
  EXPECT_EQ(decode_error(encoded_by_opencv(deep)), ErrorCode::InvalidFormat);
  EXPECT_EQ(decode_error("P5\n2 1\n65535\n\x01\x00\xff\xff"), ErrorCode::InvalidFormat);
  EXPECT_EQ(decode_error("P2\n2 1\n100\n1 101\n"), ErrorCode::InvalidFormat);
  EXPECT_EQ(decode_error("P2\n2 1\n0\n0 0\n"), ErrorCode::InvalidFormat);
  EXPECT_EQ(decode_error("GIF89a"), ErrorCode::InvalidFormat);
}

// Read a row at a time (a large upload), libpng's files give OpenCV's pixels too, palette
// ones as RGB; an interlaced one, which needs the whole image, is refused saying so.
TEST(MapImage, RowsOfLibpngsFilesAreOpenCvsAndAnInterlacedOneIsRefused) {
  const test::ScopedDir dir("image_rows");
  const cv::Mat odd = noise(23, 29, CV_8UC1, 7);
  for (const bool palette : {false, true}) {
    const std::string png = written_by_libpng(odd, false, palette), f = dir.file("rows.png");
    write_file_atomically(f, png);
    MapImageRows rows(f);
    MapImage img;
    img.width = rows.width();
    img.height = rows.height();
    img.channels = rows.channels();
    img.pixels.resize(static_cast<std::size_t>(img.width) * img.height * img.channels);
    for (int y = 0; y < img.height; ++y) rows.read_row(img.pixels.data() + static_cast<std::size_t>(y) * img.width * img.channels);
    EXPECT_TRUE(same(as_mat(img), decoded_by_opencv(png))) << "palette " << palette;
  }
  const std::string f = dir.file("interlaced.png");
  write_file_atomically(f, written_by_libpng(odd, true, false));
  try {
    MapImageRows rows(f);
    ADD_FAILURE() << "an interlaced PNG was read by rows";
  } catch (const EngineError& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidFormat);
    EXPECT_NE(std::string(e.what()).find("interlaced PNG"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drift
