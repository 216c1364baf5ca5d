#include "dataset/camera_info.h"

#include <cmath>

#include "common/error.h"

namespace lmsckf {

CameraInfo toCameraInfo(const CameraModel& m, const std::string& frame_id) {
  CameraInfo c;
  c.frame_id = frame_id;
  c.width = static_cast<uint32_t>(m.width());
  c.height = static_cast<uint32_t>(m.height());
  const Eigen::Vector4d& d = m.distortion();
  if (m.distortionModel() == DistortionModel::kRadialTangential) {
    c.distortion_model = kPlumbBob;
    c.d = {d(0), d(1), d(2), d(3), 0.0};
  } else {
    c.distortion_model = kEquidistant;
    c.d = {d(0), d(1), d(2), d(3)};
  }
  c.k = {m.fu(), 0.0, m.cu(), 0.0, m.fv(), m.cv(), 0.0, 0.0, 1.0};
  c.r = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  c.p = {m.fu(), 0.0, m.cu(), 0.0, 0.0, m.fv(), m.cv(), 0.0, 0.0, 0.0, 1.0, 0.0};
  return c;
}

CameraModel cameraModelFromInfo(const CameraInfo& c, const std::string& source) {
  if (c.width == 0 || c.height == 0) throw InputError(source, "width/height is zero", InputFault::kMalformed);
  for (double x : c.k)
    if (!std::isfinite(x)) throw InputError(source, "k has a non-finite number", InputFault::kNonFinite);
  for (double x : c.d)
    if (!std::isfinite(x)) throw InputError(source, "d has a non-finite number", InputFault::kNonFinite);
  if (!(c.k[0] > 0.0 && c.k[4] > 0.0))
    throw InputError(source, "k: focal lengths must be positive (an all-zero k means an uncalibrated camera)",
                     InputFault::kMalformed);
  if (c.k[1] != 0.0) throw InputError(source, "k: non-zero skew k[1] is not supported", InputFault::kMalformed);
  if (c.k[3] != 0.0 || c.k[6] != 0.0 || c.k[7] != 0.0 || c.k[8] != 1.0)
    throw InputError(source, "k is not [fx 0 cx; 0 fy cy; 0 0 1]", InputFault::kMalformed);
  DistortionModel model;
  if (c.distortion_model == kPlumbBob) {
    if (c.d.size() != 4 && c.d.size() != 5)
      throw InputError(source,
                       "plumb_bob needs 5 coefficients in d (k1 k2 p1 p2 k3), has " + std::to_string(c.d.size()),
                       InputFault::kMalformed);
    if (c.d.size() == 5 && c.d[4] != 0.0)
      throw InputError(source, "plumb_bob with k3 != 0 is not supported (radial-tangential has k1 k2 p1 p2)",
                       InputFault::kMalformed);
    model = DistortionModel::kRadialTangential;
  } else if (c.distortion_model == kEquidistant) {
    if (c.d.size() != 4)
      throw InputError(source, "equidistant needs 4 coefficients in d (k1..k4), has " + std::to_string(c.d.size()),
                       InputFault::kMalformed);
    model = DistortionModel::kEquidistant;
  } else {
    throw InputError(source, "distortion_model '" + c.distortion_model + "' is not supported (plumb_bob, equidistant)",
                     InputFault::kMalformed);
  }
  return CameraModel(static_cast<int>(c.width), static_cast<int>(c.height),
                     Eigen::Vector4d(c.k[0], c.k[4], c.k[2], c.k[5]), model,
                     Eigen::Vector4d(c.d[0], c.d[1], c.d[2], c.d[3]));
}

}  // namespace lmsckf
