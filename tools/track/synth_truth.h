#pragma once
// Checks tracks of a lmsckf_synth sequence against the true geometry: the
// world point behind a track's first cam0 pixel (ray cast into the synthetic
// scene) must reproject, at every later frame, within a threshold of the
// tracked pixel in cam0 and, when stereo-matched, in cam1.
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "common/feature_frame.h"
#include "synth/generator.h"

namespace lmsckf::track {

struct TruthFrameStats {
  int observations = 0;  ///< tracked observations (age >= 2) with a known landmark
  int bad_cam0 = 0;      ///< cam0 reprojection error > threshold
  int stereo = 0;        ///< stereo observations checked (any age)
  int bad_cam1 = 0;      ///< cam1 reprojection error > threshold
  double light = 1.0;    ///< illumination factor of the frame
};

class SynthTruthChecker {
 public:
  SynthTruthChecker(const synth::SynthConfig& config, double threshold_px);
  TruthFrameStats check(const FeatureFrame& frame);
  /// Also write every checked observation (t_ns,id,age,err_cam0_px,err_cam1_px; -1 = not checked).
  void dumpObservations(std::ostream* out) { dump_ = out; }
  const synth::SyntheticWorld& world() const { return *world_; }

 private:
  std::unique_ptr<synth::SyntheticWorld> world_;
  double threshold_px_;
  std::ostream* dump_ = nullptr;
  std::map<uint64_t, std::optional<Eigen::Vector3d>> landmarks_;
};

}  // namespace lmsckf::track
