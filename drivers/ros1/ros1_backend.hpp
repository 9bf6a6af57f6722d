#pragma once
// The ROS 1 side of seekd-ros1-driver, behind a plain interface: Debian's ROS 1 message headers
// need C++17 (std::allocator<void>::rebind is gone in C++20), so this part is compiled as C++17
// and includes neither ROS nor seekd headers here. ros1_robot.hpp makes a seekd adapter of it.
//
// A Backend drives the robot the ROS way: navigation by move_base's action, the pose from tf
// (map -> base_link), turns and straight drives by cmd_vel closed on odometry, obstruction and
// surfaces from a LaserScan, frames from an Image + CameraInfo topic.

#include <functional>
#include <memory>
#include <string>

namespace seekd::ros1 {

// An outcome with google.rpc.Code's numbers (0 OK, 1 CANCELLED, 4 DEADLINE_EXCEEDED, 9
// FAILED_PRECONDITION, 10 ABORTED, 13 INTERNAL, 14 UNAVAILABLE).
struct Outcome {
  int code = 0;
  std::string message;
  bool ok() const { return code == 0; }
};

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

struct Frame {
  std::string png;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double x = 0, y = 0, z = 0, qx = 0, qy = 0, qz = 0, qw = 1;  // camera in the map frame
  double stamp_s = 0;
};

struct Options {
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  std::string move_base = "move_base";  // the action's namespace
  std::string cmd_vel = "cmd_vel";
  std::string odom = "odom";
  std::string scan = "scan";
  std::string image = "camera/image_raw";
  std::string camera_info = "camera/camera_info";
  double linear_mps = 0.2;   // cmd_vel speed for straight drives
  double angular_rps = 0.6;  // and for turns
  double footprint_radius_m = 0.25;
  double control_hz = 20;
};

// The camera in 3D as the driver describes it to seekd, for furniture with levels: a fixed
// camera (the driver does not tilt a head) camera_height_m up (0: not described), pitched
// camera_pitch_deg below the horizontal, with its fields of view and range.
struct CameraSettings {
  double height_m = 0;
  double pitch_deg = 20;
  double horizontal_fov_deg = 60;
  double vertical_fov_deg = 47;
  double range_m = 2.5;
};

// The driver's settings: private ROS parameters (~listen, ~robot_id, ~tls_cert, ~tls_key, the
// camera's ~camera_height_m, ~camera_pitch_deg, ~camera_hfov_deg, ~camera_vfov_deg,
// ~camera_range_m and the Options' names).
struct Settings {
  std::string listen = "127.0.0.1:50061";
  std::string robot_id = "ros-1";
  std::string tls_cert, tls_key;
  CameraSettings camera;
  Options robot;
};

// ros::init (without ROS's SIGINT handler), the parameters, and a spinner of two threads.
Settings StartRos(int& argc, char** argv);
void StopRos();
double RosNowS();  // ROS time (simulated time under /use_sim_time)

class Backend {
 public:
  explicit Backend(Options options);
  ~Backend();

  Outcome GetPose(Pose& out, double timeout_s);
  // `stopped` is asked every 50 ms; true cancels the goal.
  Outcome Navigate(const Pose& goal, double timeout_s, const std::function<bool()>& stopped);
  Outcome Rotate(double angle_rad, double timeout_s);
  Outcome DriveStraight(double distance_m, double timeout_s);
  Outcome ApproachSurface(double distance_m, double timeout_s);
  Outcome ObstructionAhead(double range_m, bool& obstructed);
  Outcome Stop();
  Outcome Capture(Frame& out, double timeout_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seekd::ros1
