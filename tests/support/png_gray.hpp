#pragma once
// A grey PNG decoded by libpng's simplified reader (not Drift's decoder, which uses its
// row-by-row interface), for tests that look at the images the server and the tiles make.
#include <opencv2/core.hpp>
#include <string>

namespace drift::test {

// The image as 8-bit grey; empty when libpng cannot read it or it is not grey.
cv::Mat png_gray(const std::string& bytes);
cv::Mat png_gray_file(const std::string& path);

}  // namespace drift::test
