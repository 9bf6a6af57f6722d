#pragma once
// Camera geometry and the simulated camera's renderer: a pinhole camera on the robot, rays
// from pixels onto furniture tops, and frames drawn from a floor, the furniture's top faces and
// objects as upright pictures (their reference images) seen in true perspective, with blur,
// noise, a lighting change and occlusion.
//
// Frames: the map's is x, y on the floor and z up (m). The camera's is the optical frame
// (x right, y down, z forward), as ROS names it `*_optical_frame`.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

namespace seekd::vision {

struct Pinhole {
  int width = 640, height = 480;
  double fx = 554, fy = 554, cx = 320, cy = 240;  // px; 60 degrees across
};

struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // map from camera
  Eigen::Vector3d position{0, 0, 0};                        // m, map frame
};

// A camera height_m above the floor at (x, y), looking along yaw, tilted down by pitch_rad.
CameraPose MountedCamera(double x, double y, double yaw, double height_m, double pitch_rad);

// The pixel where a map point appears; nullopt when it is behind the camera.
std::optional<cv::Point2f> Project(const Pinhole& k, const CameraPose& pose,
                                   const Eigen::Vector3d& point);
// The unit ray (map frame) through a pixel.
Eigen::Vector3d Ray(const Pinhole& k, const CameraPose& pose, cv::Point2f pixel);
// Where the ray from the camera meets the horizontal plane z = height_m in front of it.
std::optional<Eigen::Vector3d> HitPlane(const CameraPose& pose, const Eigen::Vector3d& ray,
                                        double height_m);

struct Surface {
  std::vector<Eigen::Vector2d> polygon;  // m, map frame
  double height_m = 0;
};

struct Card {
  cv::Mat texture;                       // grey, the object's picture
  std::array<Eigen::Vector3d, 4> corners;  // top-left, top-right, bottom-right, bottom-left
  double occluded = 0;                   // share of its width hidden behind something
};

// A picture width_m wide standing upright with its bottom edge's centre at `base`, its face
// turned towards `facing_yaw` (the direction the face looks).
Card UprightCard(cv::Mat texture, const Eigen::Vector3d& base, double facing_yaw, double width_m);

struct Conditions {
  double blur_sigma_px = 0;
  double noise_sd = 0;  // grey levels
  double gain = 1, bias = 0;  // lighting: out = gain * in + bias
};

// A grey frame of the scene.
cv::Mat Render(const Pinhole& k, const CameraPose& pose, const std::vector<Surface>& surfaces,
               const std::vector<Card>& cards, const Conditions& conditions,
               std::mt19937_64& rng);

// The conditions applied to a grey image in place: lighting, then blur, then noise.
void Degrade(const Conditions& conditions, std::mt19937_64& rng, cv::Mat& grey);

}  // namespace seekd::vision
