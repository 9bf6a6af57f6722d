#include "seekd/maps/map_picture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "seekd/maps/image_codec.hpp"

namespace seekd::maps {
namespace {

// The map image as one grey channel (seekd stores maps as PGM or PNG).
Result<cv::Mat> DecodeGrey(std::string_view bytes) {
  auto image = DecodeImage(bytes);
  if (!image.ok()) return Status::InvalidArgument("the map image does not decode");
  static constexpr int kToGrey[] = {-1, -1, cv::COLOR_RGB2GRAY, cv::COLOR_RGBA2GRAY};
  cv::Mat decoded(image->height, image->width, CV_8UC(image->channels), image->pixels.data());
  cv::Mat grey;
  if (image->channels == 1) {
    grey = decoded.clone();
  } else if (image->channels == 2) {
    cv::extractChannel(decoded, grey, 0);
  } else {
    cv::cvtColor(decoded, grey, kToGrey[image->channels]);
  }
  return grey;
}

}  // namespace

Result<MapPicture> MapPicture::FromImage(std::string_view bytes, const GridInfo& info,
                                         int longest_px, int header_px) {
  SEEKD_ASSIGN_OR_RETURN(auto grey, DecodeGrey(bytes));
  const int scale = std::max(1, static_cast<int>(std::lround(static_cast<double>(longest_px) /
                                                             std::max(grey.cols, grey.rows))));
  cv::Mat base;
  cv::resize(grey, base, {}, scale, scale, cv::INTER_NEAREST);
  base.convertTo(base, -1, 0.45, 140);  // lighter, so that the drawing stands out
  cv::Mat canvas;
  cv::cvtColor(base, canvas, cv::COLOR_GRAY2BGR);
  cv::copyMakeBorder(canvas, canvas, header_px, 0, 0, 0, cv::BORDER_CONSTANT,
                     cv::Scalar(255, 255, 255));
  return MapPicture(std::move(canvas), info, scale, header_px);
}

cv::Point MapPicture::Px(double x, double y) const {
  const double col = (x - info_.origin_x) / info_.resolution;
  const double row = info_.height - (y - info_.origin_y) / info_.resolution;
  return {static_cast<int>(std::lround(col * scale_)),
          static_cast<int>(std::lround(row * scale_)) + header_px_};
}

const cv::Scalar& MapPicture::Colour(size_t i) {
  static const cv::Scalar kPalette[] = {{180, 119, 31},  {14, 127, 255},  {44, 160, 44},
                                        {40, 39, 214},   {189, 103, 148}, {75, 86, 140},
                                        {194, 119, 227}, {34, 189, 188}};
  return kPalette[i % 8];
}

std::vector<cv::Point> MapPicture::Points(const Polygon& polygon) const {
  std::vector<cv::Point> out;
  for (const auto& p : polygon) out.push_back(Px(p.x(), p.y()));
  return out;
}

void MapPicture::DrawFurniture(const std::vector<NamedPolygon>& furniture) {
  cv::Mat overlay = canvas_.clone();
  for (size_t i = 0; i < furniture.size(); ++i) {
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{Points(furniture[i].polygon)},
                 Colour(i));
  }
  cv::addWeighted(overlay, 0.35, canvas_, 0.65, 0, canvas_);
  for (size_t i = 0; i < furniture.size(); ++i) {
    cv::polylines(canvas_, Points(furniture[i].polygon), true, Colour(i), 2, cv::LINE_AA);
  }
}

void MapPicture::DrawNames(const std::vector<NamedPolygon>& furniture,
                           const std::vector<std::string>& labels) {
  for (size_t i = 0; i < furniture.size(); ++i) {
    const Polygon& polygon = furniture[i].polygon;
    if (polygon.empty()) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : polygon) mean += p / static_cast<double>(polygon.size());
    const std::string& label = labels.empty() ? furniture[i].name : labels[i];
    const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr);
    cv::Point at = Px(mean.x(), mean.y());
    at.x = std::clamp(at.x - size.width / 2, 2, std::max(2, canvas_.cols - size.width - 2));
    cv::rectangle(canvas_, {at.x - 2, at.y - size.height - 3}, {at.x + size.width + 2, at.y + 4},
                  cv::Scalar(255, 255, 255), -1);
    cv::putText(canvas_, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1,
                cv::LINE_AA);
  }
}

Result<std::string> MapPicture::Png() const {
  cv::Mat rgb;
  cv::cvtColor(canvas_, rgb, cv::COLOR_BGR2RGB);
  Image8 image{rgb.cols, rgb.rows, 3, std::vector<std::uint8_t>(rgb.datastart, rgb.dataend)};
  return EncodePng(image);
}

}  // namespace seekd::maps
