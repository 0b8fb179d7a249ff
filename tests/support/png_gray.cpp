#include "tests/support/png_gray.hpp"

#include <png.h>

#include "engine/core/file_io.hpp"

namespace drift::test {

cv::Mat png_gray(const std::string& bytes) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return {};
  if ((image.format & PNG_FORMAT_FLAG_COLOR) != 0 || (image.format & PNG_FORMAT_FLAG_LINEAR) != 0) {
    png_image_free(&image);
    return {};
  }
  image.format = PNG_FORMAT_GRAY;
  cv::Mat out(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC1);
  if (!png_image_finish_read(&image, nullptr, out.data, static_cast<png_int_32>(out.step[0]), nullptr)) return {};
  return out;
}

cv::Mat png_gray_file(const std::string& path) { return png_gray(read_file(path, std::uint64_t{256} << 20)); }

}  // namespace drift::test
