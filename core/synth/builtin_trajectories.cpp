#include "synth/builtin_trajectories.h"

#include <cmath>

#include "common/error.h"

namespace lmsckf::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pose {
  Eigen::Vector3d p;
  double yaw, pitch, roll;  // heading of the camera axis, small tilts (rad)
};

// R_W_B for EuRoC's body convention: body x up, body z = viewing direction.
Eigen::Quaterniond bodyRotation(double yaw, double pitch, double roll) {
  Eigen::Matrix3d R_W_view;  // columns: body x (up), body y, body z (forward)
  const Eigen::Vector3d fwd(std::cos(yaw), std::sin(yaw), 0.0), up(0.0, 0.0, 1.0);
  R_W_view.col(0) = up;
  R_W_view.col(1) = fwd.cross(up);
  R_W_view.col(2) = fwd;
  // Pitch: about body y (tilts the view up/down); roll: about the view axis z.
  const Eigen::Matrix3d R = R_W_view * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Eigen::Quaterniond(R).normalized();
}

double smoothstep(double x) {  // C2 quintic ramp 0 -> 1 on [0, 1]
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

Pose demo(double t) {
  // Still until 2 s, take-off (0.6 m up) over 3 s, then a slow Lissajous wander.
  const double lift = smoothstep((t - 2.0) / 3.0);
  const double move = smoothstep((t - 3.0) / 4.0);
  const double tm = std::max(0.0, t - 3.0);
  Pose p;
  p.p = Eigen::Vector3d(0.8 * move * std::sin(2.0 * kPi * tm / 16.0), 0.6 * move * std::sin(2.0 * kPi * tm / 11.0),
                        0.3 + 0.6 * lift + 0.1 * move * std::sin(2.0 * kPi * tm / 7.0));
  p.yaw = 0.6 * move * std::sin(2.0 * kPi * tm / 13.0);
  p.pitch = -0.05 * lift + 0.08 * move * std::sin(2.0 * kPi * tm / 5.0);
  p.roll = 0.05 * move * std::sin(2.0 * kPi * tm / 6.0);
  return p;
}

Pose stopgo(double t) {
  // Still until 2 s, then hops between four waypoints: 2.5 s of motion (C2 ramps: zero velocity and
  // acceleration at both ends), 1.5 s still, repeated. Every stop is long enough for a static
  // (re-)initialization (still window 1 s): the fault suite restarts the backend on it.
  struct Waypoint {
    double x, y, z, yaw;
  };
  static const Waypoint w[4] = {
      {0.0, 0.0, 0.3, 0.0}, {0.5, 0.3, 0.8, 0.35}, {0.9, -0.2, 0.7, -0.2}, {0.3, -0.4, 0.9, 0.3}};
  const double move_s = 2.5, still_s = 1.5, cycle_s = move_s + still_s;
  const double tm = std::max(0.0, t - 2.0);
  const int hop = static_cast<int>(std::floor(tm / cycle_s));
  const double s = smoothstep((tm - hop * cycle_s) / move_s);
  const Waypoint& a = w[hop % 4];
  const Waypoint& b = w[(hop + 1) % 4];
  Pose p;
  p.p = Eigen::Vector3d(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z));
  p.yaw = a.yaw + s * (b.yaw - a.yaw);
  p.pitch = -0.05 * std::sin(kPi * s);
  p.roll = 0.04 * std::sin(kPi * s);
  return p;
}

Pose circle(double t) {
  const double ph = 2.0 * kPi * t / 12.0;
  Pose p;
  p.p = Eigen::Vector3d(1.5 * std::cos(ph), 1.5 * std::sin(ph), 1.2 + 0.15 * std::sin(2.0 * ph));
  p.yaw = ph + 0.5 * kPi + 0.4 * std::sin(0.5 * ph) - 0.3;  // roughly tangential, swinging
  p.pitch = 0.1 * std::sin(3.0 * ph);
  p.roll = 0.08 * std::sin(2.0 * ph + 0.3);
  return p;
}

Pose figure8(double t) {
  const double ph = 2.0 * kPi * t / 14.0;
  Pose p;
  p.p = Eigen::Vector3d(2.0 * std::sin(ph), 1.0 * std::sin(2.0 * ph), 1.3 + 0.25 * std::sin(3.0 * ph));
  p.yaw = 0.9 * std::sin(ph) + 0.3 * std::sin(2.0 * ph);
  p.pitch = 0.12 * std::sin(2.0 * ph + 1.0);
  p.roll = 0.1 * std::sin(3.0 * ph);
  return p;
}

}  // namespace

std::vector<std::string> builtinTrajectoryNames() {
  return {"demo", "circle", "figure8", "stopgo"};
}

std::vector<GroundTruthSample> builtinTrajectory(const std::string& name, double duration_s, int64_t t0_ns) {
  Pose (*fn)(double) = nullptr;
  if (name == "demo") fn = demo;
  if (name == "circle") fn = circle;
  if (name == "figure8") fn = figure8;
  if (name == "stopgo") fn = stopgo;
  if (!fn) throw InputError("--builtin", "unknown trajectory '" + name + "' (use demo, circle, figure8 or stopgo)");
  if (!(duration_s > 0.0)) throw InputError("--builtin", "duration must be positive");
  const int64_t step_ns = 5'000'000;  // 200 Hz
  const int64_t n = static_cast<int64_t>(std::ceil(duration_s * 200.0)) + 1;
  std::vector<GroundTruthSample> out(static_cast<size_t>(n));
  for (int64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * 0.005;
    const Pose p = fn(t);
    out[k].t_ns = t0_ns + k * step_ns;
    out[k].p_W_B = p.p;
    out[k].q_W_B_hamilton = bodyRotation(p.yaw, p.pitch, p.roll);
  }
  return out;
}

}  // namespace lmsckf::synth
