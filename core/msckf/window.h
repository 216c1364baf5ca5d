#pragma once
// Sliding-window management (S-MSCKF's removeLostFeatures and
// pruneCamStateBuffer): tracks that ended are used in an update and dropped;
// when the window holds more than max_clones, two redundant clones are chosen
// (rotation / translation / tracking-rate test against a key clone), every
// track seen in them is used on those clones, then the clones are removed.
#include <Eigen/Geometry>
#include <vector>

#include "common/feature_frame.h"
#include "msckf/chi2.h"
#include "msckf/feature.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"
#include "msckf/triangulation.h"
#include "msckf/update.h"

namespace lmsckf::msckf {

/// Counters of one frame's visual update (reported in EstimatorStatus::last_update).
struct UpdateStats {
  int candidates = 0;  ///< features that reached the chi2 gate
  int used = 0;        ///< features in the update
  int chi2_rejected = 0;
  int triangulation_failed = 0;
  int rows = 0;                  ///< stacked rows before QR compression
  double max_nis_per_dof = 0.0;  ///< largest accepted r^T S^-1 r / dof
  void add(const UpdateStats& o);
};

/// The two clones S-MSCKF would remove (needs >= 5 clones).
std::vector<int64_t> findRedundantClones(const FilterState& x, double tracking_rate, const MsckfConfig& config);

/// The tracks of one frame after they were added to the map.
struct FrameTracks {
  std::vector<uint64_t> ids;   ///< track ids seen in the frame, sorted, unique
  double tracking_rate = 0.0;  ///< share of them already in the map
  int dropped = 0;             ///< non-finite observations dropped
};

/// The visual updater: owns the map of feature tracks and applies the stereo
/// measurements of a frame. One frame of window management, in a single EKF update:
///  1. every track not seen in the current frame is triangulated, projected
///     and gated on all its clones, then erased;
///  2. when the window holds more than max_clones, the tracks seen in the two
///     redundant clones are used on those clones (tracks longer than the
///     window are used before their old views go), then the clones and those
///     observations are removed.
class VisualUpdater {
 public:
  /// fu_px: cam0 focal length, converts the pixel options (pixel noise, reprojection error) to normalized units.
  VisualUpdater(const MsckfConfig& config, const Eigen::Isometry3d& T_C1_C0, double fu_px);

  /// Adds the frame's observations (taken at the newest clone, stamp frame.t_ns) to the track map.
  FrameTracks addObservations(const FeatureFrame& frame);
  /// Steps 1 and 2 above for the frame whose tracks `tracks` are.
  UpdateStats update(FilterState& x, const FrameTracks& tracks);
  /// Forgets every track (filter restart).
  void reset() { features_.clear(); }

  const FeatureMap& features() const { return features_; }
  const Eigen::Isometry3d& T_C1_C0() const { return T_C1_C0_; }

 private:
  bool gateFeature(Feature& f, const FilterState& x, const std::vector<int64_t>& clone_ids, FeatureGate& gate,
                   std::vector<FeatureJacobian>& out, UpdateStats& stats) const;

  MsckfConfig config_;
  Eigen::Isometry3d T_C1_C0_;
  TriangulationParams triangulation_;
  Chi2Table chi2_;
  double sigma2_;        ///< variance of one normalized coordinate
  Eigen::Vector3d g_G_;  ///< for the observability constraint
  FeatureMap features_;
};

}  // namespace lmsckf::msckf
