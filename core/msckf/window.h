#pragma once
// Sliding-window management (S-MSCKF's removeLostFeatures and
// pruneCamStateBuffer): tracks that ended are used in an update and dropped;
// when the window holds more than max_clones, two redundant clones are chosen
// (rotation / translation / tracking-rate test against a key clone), every
// track seen in them is used on those clones, then the clones are removed.
#include <Eigen/Geometry>
#include <vector>

#include "msckf/chi2.h"
#include "msckf/feature.h"
#include "msckf/msckf_config.h"
#include "msckf/state.h"
#include "msckf/triangulation.h"

namespace lmsckf::msckf {

/// Counters of one frame's updates.
struct UpdateStats {
  int candidates = 0;  ///< features that reached the chi2 gate
  int used = 0;        ///< features in the update
  int chi2_rejected = 0;
  int triangulation_failed = 0;
  int rows = 0;                  ///< stacked rows before QR compression
  double max_nis_per_dof = 0.0;  ///< largest accepted r^T S^-1 r / dof
  void add(const UpdateStats& o);
};

struct UpdateContext {
  const MsckfConfig* config = nullptr;
  Eigen::Isometry3d T_C1_C0 = Eigen::Isometry3d::Identity();
  TriangulationParams triangulation;
  const Chi2Table* chi2 = nullptr;
  double sigma2 = 1e-5;  ///< variance of one normalized coordinate
  Eigen::Vector3d g_G = Eigen::Vector3d(0.0, 0.0, -9.81);
};

/// The two clones S-MSCKF would remove (needs >= 5 clones).
std::vector<int64_t> findRedundantClones(const FilterState& x, double tracking_rate, const MsckfConfig& config);

/// One frame of window management, in a single EKF update:
///  1. every track not seen in the current frame (`current_ids` sorted) is
///     triangulated, projected and gated on all its clones, then erased;
///  2. when the window holds more than max_clones, the tracks seen in the two
///     redundant clones are used on those clones (tracks longer than the
///     window are used before their old views go), then the clones and those
///     observations are removed.
UpdateStats updateWindow(FilterState& x, FeatureMap& features, const std::vector<uint64_t>& current_ids,
                         double tracking_rate, const UpdateContext& ctx);

}  // namespace lmsckf::msckf
