#include "seekd/vision/codec.hpp"

#include <turbojpeg.h>

#include <memory>
#include <opencv2/imgproc.hpp>

#include "seekd/maps/image_codec.hpp"

namespace seekd::vision {

namespace {

using Handle = std::unique_ptr<void, int (*)(tjhandle)>;

Status TooBig(long width, long height, long max_pixels) {
  return Status::InvalidArgument("the image has " + std::to_string(width) + "x" +
                                 std::to_string(height) + " pixels; at most " +
                                 std::to_string(max_pixels) + " are accepted");
}

Result<cv::Mat> DecodeJpeg(std::string_view bytes, long max_pixels, bool colour) {
  Handle tj(tjInitDecompress(), tjDestroy);
  if (!tj) return Status::Internal("libjpeg-turbo cannot start");
  auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const auto size = static_cast<unsigned long>(bytes.size());
  int width = 0, height = 0, subsampling = 0, colourspace = 0;
  if (tjDecompressHeader3(tj.get(), data, size, &width, &height, &subsampling, &colourspace) != 0) {
    return Status::InvalidArgument(std::string("the JPEG's header cannot be read: ") +
                                   tjGetErrorStr2(tj.get()));
  }
  if (width <= 0 || height <= 0) return Status::InvalidArgument("the JPEG has no pixels");
  if (static_cast<long>(width) * height > max_pixels) return TooBig(width, height, max_pixels);
  cv::Mat out(height, width, colour ? CV_8UC3 : CV_8U);
  if (tjDecompress2(tj.get(), data, size, out.data, 0, 0, height, colour ? TJPF_BGR : TJPF_GRAY,
                    0) != 0 &&
      tjGetErrorCode(tj.get()) == TJERR_FATAL) {
    return Status::InvalidArgument(std::string("the JPEG cannot be decoded: ") +
                                   tjGetErrorStr2(tj.get()));
  }
  return out;
}

// A decoded PNG's channels (grey, grey + alpha, RGB, RGBA) as grey or BGR.
cv::Mat Convert(const cv::Mat& in, bool colour) {
  cv::Mat out;
  switch (in.channels()) {
    case 1: out = in.clone(); break;
    case 2: cv::extractChannel(in, out, 0); break;
    case 3: cv::cvtColor(in, out, colour ? cv::COLOR_RGB2BGR : cv::COLOR_RGB2GRAY); return out;
    default: cv::cvtColor(in, out, colour ? cv::COLOR_RGBA2BGR : cv::COLOR_RGBA2GRAY); return out;
  }
  if (colour) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  return out;
}

Result<cv::Mat> DecodePng(std::string_view bytes, long max_pixels, bool colour) {
  SEEKD_ASSIGN_OR_RETURN(auto header, maps::ReadImageHeader(bytes));
  if (header.width * header.height > static_cast<std::uint64_t>(max_pixels)) {
    return TooBig(static_cast<long>(header.width), static_cast<long>(header.height), max_pixels);
  }
  SEEKD_ASSIGN_OR_RETURN(auto image, maps::DecodeImage(bytes));
  const cv::Mat wrapped(image.height, image.width, CV_8UC(image.channels), image.pixels.data());
  return Convert(wrapped, colour);
}

Result<cv::Mat> Decode(std::string_view bytes, long max_pixels, bool colour) {
  if (bytes.empty()) return Status::InvalidArgument("the image is empty");
  if (bytes.size() >= 8 && bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n") {
    return DecodePng(bytes, max_pixels, colour);
  }
  if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xff\xd8\xff") {
    return DecodeJpeg(bytes, max_pixels, colour);
  }
  return Status::InvalidArgument("the image is neither PNG nor JPEG");
}

}  // namespace

Result<cv::Mat> DecodeGrey(std::string_view bytes, long max_pixels) {
  return Decode(bytes, max_pixels, /*colour=*/false);
}

Result<cv::Mat> DecodeBgr(std::string_view bytes, long max_pixels) {
  return Decode(bytes, max_pixels, /*colour=*/true);
}

Result<std::string> EncodeJpeg(const cv::Mat& image, int quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return Status::InvalidArgument("only 8-bit grey or BGR images are written as JPEG");
  }
  const cv::Mat dense = image.isContinuous() ? image : image.clone();
  Handle tj(tjInitCompress(), tjDestroy);
  if (!tj) return Status::Internal("libjpeg-turbo cannot start");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  const bool grey = dense.channels() == 1;
  const int rc = tjCompress2(tj.get(), dense.data, dense.cols, 0, dense.rows,
                             grey ? TJPF_GRAY : TJPF_BGR, &out, &size,
                             grey ? TJSAMP_GRAY : TJSAMP_420, quality, 0);
  std::unique_ptr<unsigned char, void (*)(unsigned char*)> owned(out, tjFree);
  if (rc != 0) return Status::Internal(std::string("JPEG encoding: ") + tjGetErrorStr2(tj.get()));
  return std::string(reinterpret_cast<const char*>(out), size);
}

Result<std::string> EncodePng(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return Status::InvalidArgument("only 8-bit grey or BGR images are written as PNG");
  }
  maps::Image8 out;
  out.width = image.cols, out.height = image.rows, out.channels = image.channels();
  cv::Mat rgb;
  if (image.channels() == 3) {
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = image.isContinuous() ? image : image.clone();
  }
  out.pixels.assign(rgb.datastart, rgb.dataend);
  return maps::EncodePng(out);
}

}  // namespace seekd::vision
