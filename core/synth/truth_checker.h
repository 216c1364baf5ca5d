#pragma once
// Checks tracks of a lmsckf_synth sequence against the true geometry (used by
// `lmsckf_track --synth-truth` and tests/track/test_track_truth): the
// world point behind a track's first cam0 pixel (ray cast into the synthetic
// scene) must reproject, at every later frame, within a threshold of the
// tracked pixel in cam0 and, when stereo-matched, in cam1.
//
// A corner at an occlusion boundary (a box edge in front of a wall) is not a
// fixed 3D point: the T-junction slides along the background as the camera
// moves, and a pixel a fraction of a pixel off the edge ray-casts onto the
// other surface. Such tracks are recognised by a depth discontinuity within
// kOcclusionRadiusPx of their first pixel and counted separately (they are
// included in the totals: no error is hidden). A tracker cannot reject them
// from two views; the backend's chi2 gate has to.
//
// Which surface such a track belongs to is not decided by the one ray through
// its first pixel: a corner of a box's silhouette tracked on the box is a
// fixed point of the box even when its first pixel, 0.3 px off the edge,
// ray-casts onto the wall behind. Such a track's point is on the ray of its
// first pixel at one of the depths of the surfaces hit within
// kOcclusionRadiusPx of that pixel; the depth that fits its observations so
// far best (least squares, errors capped at 10 px) is its landmark. A
// T-junction, which slides along the background, fits none of them for long. The counts of the one-ray
// check are kept (`*_birth_ray`).
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "common/feature_frame.h"
#include "synth/generator.h"

namespace lmsckf::synth {

/// Counts of one checked frame.
struct TruthFrameStats {
  int observations = 0;  ///< tracked observations (age >= 2) with a known landmark
  int bad_cam0 = 0;      ///< cam0 reprojection error > threshold
  int stereo = 0;        ///< stereo observations checked (any age)
  int bad_cam1 = 0;      ///< cam1 reprojection error > threshold
  /// cam1 pixel farther than the threshold from the projection of the point
  /// ray-cast from the same frame's cam0 pixel: the stereo match itself is
  /// wrong (not the cam0 track's drift since its first frame).
  int bad_cam1_now = 0;
  /// bad_cam0 / bad_cam1 when every track is checked against the one ray
  /// through its first pixel (no surface choice for occlusion-boundary tracks).
  int bad_cam0_birth_ray = 0, bad_cam1_birth_ray = 0;
  // The subset of the counts above that belongs to tracks born on an occlusion boundary.
  int occl_observations = 0, occl_bad_cam0 = 0, occl_stereo = 0, occl_bad_cam1 = 0;
  double light = 1.0;  ///< illumination factor of the frame
};

/// Per track over everything checked so far: a track is one 3D point, so it
/// is inconsistent with the true geometry when its reprojection errors (cam0
/// observations at age >= 2 and every cam1 match, as counted per frame) have
/// an RMS above the threshold; `any_bad` is the stricter count of tracks with
/// at least one observation above it.
struct TruthTrackSummary {
  int tracks = 0;   ///< tracks with at least two checked observations
  int rms_bad = 0;  ///< RMS reprojection error > threshold
  int any_bad = 0;  ///< some observation > threshold
};

/// Builds and owns its own SyntheticWorld from `config` (the sequence's configuration), and remembers every
/// track's landmark between calls. Not thread-safe.
class SynthTruthChecker {
 public:
  /// Pixels within this radius of a track's first pixel that ray-cast to a
  /// depth off the local plane (see isOcclusionBoundary) flag the track.
  static constexpr double kOcclusionRadiusPx = 2.0;

  /// Throws what SyntheticWorld's constructor throws.
  SynthTruthChecker(const SynthConfig& config, double threshold_px);
  /// Checks one tracker output frame of the generated sequence (frames in the order the tracker made them).
  TruthFrameStats check(const FeatureFrame& frame);
  /// Also write every checked observation (t_ns,id,age,u0,v0,u1,v1,err_cam0_px,
  /// err_cam1_px,err_cam1_now_px,occlusion,err_cam0_ray_px,err_cam1_ray_px;
  /// -1 = not checked; *_ray = against the first pixel's ray only).
  /// `out` is not owned and must outlive the checks; nullptr stops the dump.
  void dumpObservations(std::ostream* out) { dump_ = out; }
  const SyntheticWorld& world() const { return *world_; }
  /// Over every frame checked so far.
  TruthTrackSummary trackSummary() const;
  /// True when the scene depth around cam0 pixel uv at camera stamp t_ns is discontinuous
  /// (ray casts at kOcclusionRadiusPx/2 and kOcclusionRadiusPx in 8
  /// directions): some sample's inverse depth is off the plane through the
  /// centre and the opposite sample by more than 2 %, and the depths span
  /// more than 3 % (a slanted plane or a box's convex edge are continuous).
  bool isOcclusionBoundary(const Eigen::Vector2d& uv_px, int64_t t_ns) const;

 private:
  struct Landmark {
    std::optional<Eigen::Vector3d> p_W;
    bool occlusion = false;
    /// Occlusion boundary: p_W first, then the other surfaces' points
    /// around the first pixel, with their running sums of squared errors.
    std::vector<Eigen::Vector3d> candidates;
    std::vector<double> sse;
    // Errors of the observations checked so far (the per-track summary).
    int n_err = 0;
    double sum_sq_err = 0.0, max_err = 0.0;
  };
  std::unique_ptr<SyntheticWorld> world_;
  double threshold_px_;
  std::ostream* dump_ = nullptr;
  std::map<uint64_t, Landmark> landmarks_;
};

}  // namespace lmsckf::synth
