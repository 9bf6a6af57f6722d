#include "plan_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/maps/map_picture.hpp"
#include "table.hpp"

namespace seekd::client {
namespace {

std::string WriteFile(const std::string& bytes, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()))) {
    return "cannot write '" + path + "'";
  }
  return "";
}

using Px = std::function<cv::Point(double, double)>;

// Each location's candidate viewpoints, in its colour.
void DrawCandidates(cv::Mat& canvas, const Px& px, const v1::SearchPlan& plan,
                    const std::map<std::string, size_t>& colour_of) {
  for (const auto& c : plan.candidates()) {
    const auto it = colour_of.find(c.location_id());
    const cv::Scalar colour = maps::MapPicture::Colour(it == colour_of.end() ? 0 : it->second);
    for (const auto& v : c.viewpoints())
      cv::circle(canvas, px(v.x(), v.y()), 2, colour, -1, cv::LINE_AA);
  }
}

void DrawRoute(cv::Mat& canvas, const Px& px, const v1::SearchPlan& plan) {
  for (const auto& step : plan.steps()) {
    std::vector<cv::Point> line;
    for (const auto& p : step.route()) line.push_back(px(p.x(), p.y()));
    if (line.size() >= 2) {
      cv::polylines(canvas, line, false, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
      cv::arrowedLine(canvas, line[line.size() - 2], line.back(), cv::Scalar(30, 30, 200), 2,
                      cv::LINE_AA, 0, line.size() == 2 ? 0.05 : 1.0);
    }
  }
}

void DrawStart(cv::Mat& canvas, const Px& px, const v1::Pose2D& start) {
  const cv::Point s = px(start.x(), start.y());
  cv::circle(canvas, s, 9, cv::Scalar(40, 160, 40), -1, cv::LINE_AA);
  const cv::Point heading(s.x + static_cast<int>(18 * std::cos(start.yaw())),
                          s.y - static_cast<int>(18 * std::sin(start.yaw())));
  cv::arrowedLine(canvas, s, heading, cv::Scalar(40, 120, 40), 2, cv::LINE_AA, 0, 0.4);
  cv::putText(canvas, "start", {s.x + 10, s.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(40, 120, 40), 1, cv::LINE_AA);
}

// The chosen viewpoints, numbered in visiting order.
void DrawSteps(cv::Mat& canvas, const Px& px, const v1::SearchPlan& plan) {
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
}

void DrawTitle(cv::Mat& canvas, const v1::Map& map, const v1::SearchPlan& plan) {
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
}

maps::GridInfo InfoOf(const v1::Map& map) {
  maps::GridInfo info;
  info.resolution = map.resolution();
  info.origin_x = map.origin().x();
  info.origin_y = map.origin().y();
  info.width = static_cast<int>(map.width());
  info.height = static_cast<int>(map.height());
  return info;
}

}  // namespace

std::string DrawPlan(const v1::Map& map, const v1::MapImage& image,
                     const std::vector<v1::Location>& locations, const v1::SearchPlan& plan,
                     const v1::Pose2D& start, const std::string& path) {
  auto picture = maps::MapPicture::FromImage(image.image_data(), InfoOf(map), 900,
                                             /*header_px=*/56);
  if (!picture.ok()) return picture.status().message();
  cv::Mat& canvas = picture->canvas();
  const Px px = [&](double x, double y) { return picture->Px(x, y); };
  std::map<std::string, int> step_of;
  for (int i = 0; i < plan.steps_size(); ++i) step_of[plan.steps(i).location_id()] = i + 1;
  std::map<std::string, size_t> colour_of;
  std::vector<maps::NamedPolygon> furniture;
  std::vector<std::string> labels;
  for (size_t i = 0; i < locations.size(); ++i) {
    colour_of[locations[i].id()] = i;
    maps::NamedPolygon f{locations[i].name(), {}};
    for (const auto& p : locations[i].polygon()) f.polygon.emplace_back(p.x(), p.y());
    furniture.push_back(std::move(f));
    labels.push_back(locations[i].name() + (step_of.count(locations[i].id()) ? "" : " (omitted)"));
  }
  picture->DrawFurniture(furniture);
  DrawCandidates(canvas, px, plan, colour_of);
  DrawRoute(canvas, px, plan);
  DrawStart(canvas, px, start);
  DrawSteps(canvas, px, plan);
  picture->DrawNames(furniture, labels);
  DrawTitle(canvas, map, plan);
  auto png = picture->Png();
  if (!png.ok()) return png.status().message();
  return WriteFile(*png, path);
}

}  // namespace seekd::client
