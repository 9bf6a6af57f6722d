#include "seekd/vision/scene.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace seekd::vision {

namespace {

constexpr double kNear = 0.05;  // m: nothing nearer the camera is drawn

Eigen::Vector3d ToCamera(const CameraPose& pose, const Eigen::Vector3d& p) {
  return pose.rotation.transpose() * (p - pose.position);
}

cv::Point2f ToPixel(const Pinhole& k, const Eigen::Vector3d& c) {
  return {static_cast<float>(k.fx * c.x() / c.z() + k.cx),
          static_cast<float>(k.fy * c.y() / c.z() + k.cy)};
}

// Sutherland-Hodgman against the near plane, in camera coordinates.
std::vector<Eigen::Vector3d> ClipNear(const std::vector<Eigen::Vector3d>& in) {
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % in.size()];
    const bool a_in = a.z() >= kNear, b_in = b.z() >= kNear;
    if (a_in) out.push_back(a);
    if (a_in != b_in) out.push_back(a + (b - a) * ((kNear - a.z()) / (b.z() - a.z())));
  }
  return out;
}

// A floor of large faint tiles and a plain wall above the horizon (grey levels 60-200).
void DrawFloor(const Pinhole& k, const CameraPose& pose, cv::Mat& frame) {
  for (int v = 0; v < frame.rows; ++v) {
    auto* row = frame.ptr<unsigned char>(v);
    for (int u = 0; u < frame.cols; ++u) {
      const Eigen::Vector3d ray = Ray(k, pose, cv::Point2f(static_cast<float>(u), static_cast<float>(v)));
      const auto hit = HitPlane(pose, ray, 0.0);
      if (!hit || (*hit - pose.position).norm() > 12) {
        row[u] = static_cast<unsigned char>(175 - v / 16);
        continue;
      }
      const int tile = (static_cast<int>(std::floor(hit->x() / 0.6)) +
                        static_cast<int>(std::floor(hit->y() / 0.6))) & 1;
      row[u] = static_cast<unsigned char>(tile ? 120 : 132);
    }
  }
}

void DrawSurface(const Pinhole& k, const CameraPose& pose, const Surface& s, int shade,
                 cv::Mat& frame) {
  std::vector<Eigen::Vector3d> cam;
  for (const auto& p : s.polygon) cam.push_back(ToCamera(pose, {p.x(), p.y(), s.height_m}));
  const auto clipped = ClipNear(cam);
  if (clipped.size() < 3) return;
  std::vector<cv::Point> px;
  for (const auto& c : clipped) {
    const cv::Point2f f = ToPixel(k, c);
    px.emplace_back(static_cast<int>(std::clamp(f.x, -1e5f, 1e5f)),
                    static_cast<int>(std::clamp(f.y, -1e5f, 1e5f)));
  }
  cv::fillPoly(frame, std::vector<std::vector<cv::Point>>{px}, cv::Scalar(shade), cv::LINE_AA);
}

void DrawCard(const Pinhole& k, const CameraPose& pose, const Card& card, std::mt19937_64& rng,
              cv::Mat& frame) {
  std::vector<cv::Point2f> dst;
  for (const auto& c : card.corners) {
    const Eigen::Vector3d cc = ToCamera(pose, c);
    if (cc.z() < kNear) return;
    dst.push_back(ToPixel(k, cc));
  }
  // Its back is blank: a picture seen from behind is not the object's face.
  const cv::Point2f e1 = dst[1] - dst[0], e2 = dst[3] - dst[0];
  if (e1.x * e2.y - e1.y * e2.x <= 0) return;
  const float w = static_cast<float>(card.texture.cols), h = static_cast<float>(card.texture.rows);
  const std::vector<cv::Point2f> src{{0, 0}, {w, 0}, {w, h}, {0, h}};
  const cv::Mat hom = cv::getPerspectiveTransform(src, dst);
  cv::warpPerspective(card.texture, frame, hom, frame.size(), cv::INTER_LINEAR,
                      cv::BORDER_TRANSPARENT);
  if (card.occluded <= 0) return;
  // Something in front: a plain block over one side of the picture, its full height.
  const bool from_left = std::uniform_int_distribution<int>(0, 1)(rng) == 1;
  const float cut = static_cast<float>(std::clamp(card.occluded, 0.0, 1.0)) * w;
  std::vector<cv::Point2f> block_src =
      from_left ? std::vector<cv::Point2f>{{0, 0}, {cut, 0}, {cut, h}, {0, h}}
                : std::vector<cv::Point2f>{{w - cut, 0}, {w, 0}, {w, h}, {w - cut, h}};
  std::vector<cv::Point2f> block_dst;
  cv::perspectiveTransform(block_src, block_dst, hom);
  std::vector<cv::Point> poly(block_dst.begin(), block_dst.end());
  cv::fillConvexPoly(frame, poly, cv::Scalar(95), cv::LINE_AA);
}

}  // namespace

CameraPose MountedCamera(double x, double y, double yaw, double height_m, double pitch_rad) {
  const Eigen::Vector3d forward(std::cos(pitch_rad) * std::cos(yaw),
                                std::cos(pitch_rad) * std::sin(yaw), -std::sin(pitch_rad));
  const Eigen::Vector3d right(std::sin(yaw), -std::cos(yaw), 0);
  const Eigen::Vector3d down = forward.cross(right);
  CameraPose pose;
  pose.rotation.col(0) = right;
  pose.rotation.col(1) = down;
  pose.rotation.col(2) = forward;
  pose.position = {x, y, height_m};
  return pose;
}

std::optional<cv::Point2f> Project(const Pinhole& k, const CameraPose& pose,
                                   const Eigen::Vector3d& point) {
  const Eigen::Vector3d c = ToCamera(pose, point);
  if (c.z() < kNear) return std::nullopt;
  return ToPixel(k, c);
}

Eigen::Vector3d Ray(const Pinhole& k, const CameraPose& pose, cv::Point2f pixel) {
  const Eigen::Vector3d c((pixel.x - k.cx) / k.fx, (pixel.y - k.cy) / k.fy, 1.0);
  return (pose.rotation * c).normalized();
}

std::optional<Eigen::Vector3d> HitPlane(const CameraPose& pose, const Eigen::Vector3d& ray,
                                        double height_m) {
  if (std::abs(ray.z()) < 1e-9) return std::nullopt;
  const double t = (height_m - pose.position.z()) / ray.z();
  if (t <= 0) return std::nullopt;
  return pose.position + t * ray;
}

Card UprightCard(cv::Mat texture, const Eigen::Vector3d& base, double facing_yaw,
                 double width_m) {
  const double height_m = width_m * texture.rows / std::max(1, texture.cols);
  // Seen from the front, the card's right runs to the viewer's right.
  const Eigen::Vector3d right(-std::sin(facing_yaw), std::cos(facing_yaw), 0);
  const Eigen::Vector3d half = right * (width_m / 2);
  const Eigen::Vector3d up(0, 0, height_m);
  Card card;
  card.texture = std::move(texture);
  card.corners = {base - half + up, base + half + up, base + half, base - half};
  return card;
}

cv::Mat Render(const Pinhole& k, const CameraPose& pose, const std::vector<Surface>& surfaces,
               const std::vector<Card>& cards, const Conditions& conditions,
               std::mt19937_64& rng) {
  cv::Mat frame(k.height, k.width, CV_8U);
  DrawFloor(k, pose, frame);
  // Far to near, so that nearer things hide farther ones.
  auto distance = [&](const Eigen::Vector3d& p) { return (p - pose.position).norm(); };
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < surfaces.size(); ++i) {
    Eigen::Vector2d c(0, 0);
    for (const auto& p : surfaces[i].polygon) c += p;
    c /= std::max<size_t>(1, surfaces[i].polygon.size());
    order.emplace_back(distance({c.x(), c.y(), surfaces[i].height_m}), i);
  }
  std::sort(order.rbegin(), order.rend());
  for (const auto& [d, i] : order) {
    DrawSurface(k, pose, surfaces[i], 70 + static_cast<int>(i * 37 % 90), frame);
  }
  std::vector<std::pair<double, size_t>> card_order;
  for (size_t i = 0; i < cards.size(); ++i) {
    card_order.emplace_back(distance((cards[i].corners[2] + cards[i].corners[3]) / 2), i);
  }
  std::sort(card_order.rbegin(), card_order.rend());
  for (const auto& [d, i] : card_order) DrawCard(k, pose, cards[i], rng, frame);

  Degrade(conditions, rng, frame);
  return frame;
}

void Degrade(const Conditions& conditions, std::mt19937_64& rng, cv::Mat& grey) {
  cv::Mat out;
  grey.convertTo(out, CV_32F, conditions.gain, conditions.bias);
  if (conditions.blur_sigma_px > 0) {
    cv::GaussianBlur(out, out, cv::Size(), conditions.blur_sigma_px);
  }
  if (conditions.noise_sd > 0) {
    cv::Mat noise(out.size(), CV_32F);
    cv::RNG cv_rng(static_cast<std::uint64_t>(rng()));
    cv_rng.fill(noise, cv::RNG::NORMAL, 0.0, conditions.noise_sd);
    out += noise;
  }
  out.convertTo(grey, CV_8U);  // saturating
}

}  // namespace seekd::vision
