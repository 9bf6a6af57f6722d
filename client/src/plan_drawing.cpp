#include "plan_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/maps/image_codec.hpp"
#include "table.hpp"

namespace seekd::client {
namespace {

const cv::Scalar kPalette[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188}};

// The map image as one grey channel (seekd stores maps as PGM or PNG).
cv::Mat DecodeGrey(const std::string& bytes) {
  auto image = maps::DecodeImage(bytes);
  if (!image.ok()) return {};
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

// Writes a BGR picture as a PNG file; an error message, or "" on success.
std::string WritePng(const cv::Mat& bgr, const std::string& path) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  maps::Image8 image{rgb.cols, rgb.rows, 3, std::vector<std::uint8_t>(rgb.datastart, rgb.dataend)};
  auto png = maps::EncodePng(image);
  if (!png.ok()) return png.status().message();
  std::ofstream out(path, std::ios::binary);
  if (!out.write(png->data(), static_cast<std::streamsize>(png->size()))) {
    return "cannot write '" + path + "'";
  }
  return "";
}

}  // namespace

std::string DrawPlan(const v1::Map& map, const v1::MapImage& image,
                     const std::vector<v1::Location>& locations, const v1::SearchPlan& plan,
                     const v1::Pose2D& start, const std::string& path) {
  cv::Mat grey = DecodeGrey(image.image_data());
  if (grey.empty()) return "the map image does not decode";
  const int scale =
      std::max(1, static_cast<int>(std::lround(900.0 / std::max(grey.cols, grey.rows))));
  cv::Mat base;
  cv::resize(grey, base, {}, scale, scale, cv::INTER_NEAREST);
  // Lighten the map so that the drawing stands out.
  base.convertTo(base, -1, 0.45, 140);
  cv::Mat canvas;
  cv::cvtColor(base, canvas, cv::COLOR_GRAY2BGR);
  const int header = 56;
  cv::copyMakeBorder(canvas, canvas, header, 0, 0, 0, cv::BORDER_CONSTANT,
                     cv::Scalar(255, 255, 255));

  const double res = map.resolution();
  auto px = [&](double x, double y) {
    const double col = (x - map.origin().x()) / res;
    const double row = map.height() - (y - map.origin().y()) / res;
    return cv::Point(static_cast<int>(std::lround(col * scale)),
                     static_cast<int>(std::lround(row * scale)) + header);
  };
  std::map<std::string, int> step_of;
  for (int i = 0; i < plan.steps_size(); ++i) step_of[plan.steps(i).location_id()] = i + 1;
  std::map<std::string, size_t> colour_of;
  for (size_t i = 0; i < locations.size(); ++i) colour_of[locations[i].id()] = i;

  // Furniture, filled translucent.
  cv::Mat overlay = canvas.clone();
  for (size_t i = 0; i < locations.size(); ++i) {
    std::vector<cv::Point> poly;
    for (const auto& p : locations[i].polygon()) poly.push_back(px(p.x(), p.y()));
    cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{poly}, kPalette[i % 8]);
  }
  cv::addWeighted(overlay, 0.35, canvas, 0.65, 0, canvas);
  for (size_t i = 0; i < locations.size(); ++i) {
    std::vector<cv::Point> poly;
    for (const auto& p : locations[i].polygon()) poly.push_back(px(p.x(), p.y()));
    cv::polylines(canvas, poly, true, kPalette[i % 8], 2, cv::LINE_AA);
  }
  // Candidate viewpoints.
  for (const auto& c : plan.candidates()) {
    const cv::Scalar colour = kPalette[colour_of[c.location_id()] % 8];
    for (const auto& v : c.viewpoints())
      cv::circle(canvas, px(v.x(), v.y()), 2, colour, -1, cv::LINE_AA);
  }
  // The route.
  for (const auto& step : plan.steps()) {
    std::vector<cv::Point> line;
    for (const auto& p : step.route()) line.push_back(px(p.x(), p.y()));
    if (line.size() >= 2) {
      cv::polylines(canvas, line, false, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
      cv::arrowedLine(canvas, line[line.size() - 2], line.back(), cv::Scalar(30, 30, 200), 2,
                      cv::LINE_AA, 0, line.size() == 2 ? 0.05 : 1.0);
    }
  }
  // Start.
  const cv::Point s = px(start.x(), start.y());
  cv::circle(canvas, s, 9, cv::Scalar(40, 160, 40), -1, cv::LINE_AA);
  const cv::Point heading(s.x + static_cast<int>(18 * std::cos(start.yaw())),
                          s.y - static_cast<int>(18 * std::sin(start.yaw())));
  cv::arrowedLine(canvas, s, heading, cv::Scalar(40, 120, 40), 2, cv::LINE_AA, 0, 0.4);
  cv::putText(canvas, "start", {s.x + 10, s.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(40, 120, 40), 1, cv::LINE_AA);
  // Chosen viewpoints, numbered in visiting order.
  for (int i = 0; i < plan.steps_size(); ++i) {
    const auto& v = plan.steps(i).viewpoint();
    const cv::Point c = px(v.x(), v.y());
    cv::circle(canvas, c, 11, cv::Scalar(255, 255, 255), -1, cv::LINE_AA);
    cv::circle(canvas, c, 11, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
    const std::string n = std::to_string(i + 1);
    const cv::Size size = cv::getTextSize(n, cv::FONT_HERSHEY_SIMPLEX, 0.5, 2, nullptr);
    cv::putText(canvas, n, {c.x - size.width / 2, c.y + size.height / 2}, cv::FONT_HERSHEY_SIMPLEX,
                0.5, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
  }
  // Labels at each polygon's vertex mean, with the step number or "omitted".
  for (size_t i = 0; i < locations.size(); ++i) {
    double x = 0, y = 0;
    for (const auto& p : locations[i].polygon()) {
      x += p.x();
      y += p.y();
    }
    const int n = std::max(1, locations[i].polygon_size());
    const auto it = step_of.find(locations[i].id());
    const std::string label = locations[i].name() + (it == step_of.end() ? " (omitted)" : "");
    const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr);
    cv::Point at = px(x / n, y / n);
    at.x = std::clamp(at.x - size.width / 2, 2, canvas.cols - size.width - 2);
    cv::rectangle(canvas, {at.x - 2, at.y - size.height - 3}, {at.x + size.width + 2, at.y + 4},
                  cv::Scalar(255, 255, 255), -1);
    cv::putText(canvas, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(20, 20, 20), 1,
                cv::LINE_AA);
  }
  // Title.
  std::string targets;
  for (const auto& t : plan.targets()) targets += (targets.empty() ? "" : ", ") + t;
  const std::string cost = v1::CostFunction_Name(plan.cost_function());
  const std::string distance = v1::DistanceKind_Name(plan.distance());
  std::string title = map.name() + ": " + targets;
  std::string subtitle = "cost " + cost + ", distance " + distance + ": " +
                         std::to_string(plan.steps_size()) + " steps, " +
                         Fixed(plan.total_distance_m(), 2) + " m, " +
                         Fixed(plan.total_time_s(), 1) + " s";
  std::transform(subtitle.begin(), subtitle.end(), subtitle.begin(),
                 [](char c) { return std::tolower(c); });
  cv::putText(canvas, title, {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(canvas, subtitle, {10, 44}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(60, 60, 60), 1,
              cv::LINE_AA);
  return WritePng(canvas, path);
}

}  // namespace seekd::client
