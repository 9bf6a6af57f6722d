#pragma once
// The image files vision reads and writes: PNG (libpng, through maps' codec) and JPEG
// (libjpeg-turbo). Not OpenCV's imgcodecs: it brings GDAL, x265 and ICU along, 185 MB that the
// container would carry for two formats.

#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include "seekd/core/status.hpp"

namespace seekd::vision {

// Decodes a PNG or JPEG as grey. The header's size is checked first, so that a small file
// claiming a huge image is refused unread. INVALID_ARGUMENT when it is neither, is corrupt, or
// has more than max_pixels pixels.
Result<cv::Mat> DecodeGrey(std::string_view bytes, long max_pixels);
// The same as 8-bit BGR (a grey image's three channels equal), for the category detector.
Result<cv::Mat> DecodeBgr(std::string_view bytes, long max_pixels);

// A grey or BGR 8-bit image as JPEG (quality 1-100) or PNG bytes.
Result<std::string> EncodeJpeg(const cv::Mat& image, int quality);
Result<std::string> EncodePng(const cv::Mat& image);

}  // namespace seekd::vision
