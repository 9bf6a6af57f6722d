#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "seekd/experiments/home_generator.hpp"

namespace seekd::experiments {

namespace {

// The scenario file seekd-lab --scenarios reads: the home's one configuration.
std::string ScenarioJson(const GeneratedHome& home) {
  nlohmann::ordered_json scenario;
  scenario["map"] = home.name + ".yaml";
  scenario["annotations"] = home.name + ".geojson";
  scenario["start_pose"] = {{"x", home.start.x()}, {"y", home.start.y()}, {"yaw", home.start.z()}};
  scenario["speed_mps"] = 0.3;
  scenario["cost_functions"] = {"normal", "weighted", "quadratic"};
  nlohmann::ordered_json configuration;
  configuration["name"] = home.name;
  configuration["targets"] = home.targets;
  configuration["priors_override"] = nlohmann::json::object();
  configuration["truth"] = nlohmann::json::array();
  for (const auto& t : home.truth) {
    configuration["truth"].push_back(
        {{"object", t.object}, {"location", t.location}, {"xy", {t.xy.x(), t.xy.y()}}});
  }
  // An array of one: under clang a plain {configuration} is the object itself.
  scenario["configurations"] = nlohmann::ordered_json::array({configuration});
  return scenario.dump(1) + "\n";
}

// The picture, 1 or 2 px per cell, y up: the free space, the furniture, the objects (the
// targets ringed) and the start as a triangle.
cv::Mat Picture(const GeneratedHome& home) {
  const maps::GridInfo& info = home.grid.info();
  const int scale = info.width > 600 ? 1 : 2;
  cv::Mat image(info.height * scale, info.width * scale, CV_8UC3);
  for (int row = 0; row < info.height; ++row) {
    for (int col = 0; col < info.width; ++col) {
      const bool free = home.grid.at(col, row) == maps::kFree;
      cv::rectangle(image, cv::Rect(col * scale, (info.height - 1 - row) * scale, scale, scale),
                    free ? cv::Scalar(255, 255, 255) : cv::Scalar(40, 40, 40), cv::FILLED);
    }
  }
  auto px = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d g = info.WorldToGrid(p);
    return cv::Point(static_cast<int>(g.x() * scale),
                     static_cast<int>((info.height - g.y()) * scale));
  };
  for (const auto& l : home.locations) {
    std::vector<cv::Point> pts;
    for (const auto& v : l.polygon) pts.push_back(px(v));
    cv::polylines(image, pts, true, cv::Scalar(200, 120, 0), 2);
  }
  for (const auto& t : home.truth) {
    const bool target =
        std::find(home.targets.begin(), home.targets.end(), t.object) != home.targets.end();
    cv::circle(image, px(t.xy), 3, cv::Scalar(0, 0, 220), cv::FILLED);
    if (target) cv::circle(image, px(t.xy), 9, cv::Scalar(0, 0, 220), 2);
  }
  const Eigen::Vector2d s = home.start.head<2>();
  const double yaw = home.start.z();
  const Eigen::Vector2d f(std::cos(yaw), std::sin(yaw)), left(-f.y(), f.x());
  std::vector<cv::Point> tri = {px(s + 0.4 * f), px(s - 0.2 * f + 0.2 * left),
                                px(s - 0.2 * f - 0.2 * left)};
  cv::fillConvexPoly(image, tri, cv::Scalar(0, 160, 0));
  return image;
}

}  // namespace

Result<std::vector<std::string>> ExportHome(const GeneratedHome& home, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Internal("cannot create '" + dir + "': " + ec.message());
  std::vector<std::string> written;
  auto write = [&](const std::string& file, const std::string& bytes) -> Status {
    const std::string path = (std::filesystem::path(dir) / file).string();
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    if (!out) return Status::Internal("cannot write '" + path + "'");
    written.push_back(path);
    return Status::Ok();
  };
  SEEKD_RETURN_IF_ERROR(write(home.name + ".yaml", home.yaml_text));
  SEEKD_RETURN_IF_ERROR(write(home.name + ".pgm", home.image));
  SEEKD_RETURN_IF_ERROR(
      write(home.name + ".geojson", maps::WriteLocationsGeoJson(home.name, home.locations)));
  SEEKD_RETURN_IF_ERROR(write(home.name + "-scenarios.json", ScenarioJson(home)));
  const std::string png = (std::filesystem::path(dir) / (home.name + ".png")).string();
  if (!cv::imwrite(png, Picture(home))) return Status::Internal("cannot write '" + png + "'");
  written.push_back(png);
  return written;
}

}  // namespace seekd::experiments
