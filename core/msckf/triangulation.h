#pragma once
// Triangulation of a finished track from all its stereo observations:
// linear least-squares start, then Levenberg-Marquardt in the inverse-depth
// parametrization (alpha, beta, rho) = (x/z, y/z, 1/z) of the first cam0 view
// (S-MSCKF's Feature::initializePosition; Mourikis 2007 Appendix).
#include <Eigen/Geometry>
#include <map>
#include <vector>

#include "msckf/feature.h"
#include "msckf/state.h"

namespace lmsckf::msckf {

/// Triangulation checks in normalized units (the VisualUpdater converts TriangulationConfig's pixels with fu).
struct TriangulationParams {
  double max_reproj_norm = 3.0 / 458.0;  ///< max reprojection error (normalized units)
  double min_parallax = 0.01;            ///< max camera-centre distance / depth
  double min_depth_m = 0.1;
  double max_depth_m = 60.0;
  int max_iterations = 10;
};

/// Why a track was (not) triangulated (counted in the backend status).
enum class TriangulationResult { kOk, kTooFewViews, kLowParallax, kBadDepth, kLargeResidual };
/// A short lower-case name for logs and counters (static storage).
const char* toString(TriangulationResult r);

/// One view: the camera pose (R_C_G, p_G_C) and the normalized observation.
struct View {
  Eigen::Matrix3d R_C_G;
  Eigen::Vector3d p_G_C;
  Eigen::Vector2d xy;
};

/// The cam0 and cam1 views of the observations whose clone is in `clones`.
std::vector<View> collectViews(const Feature& f, const std::map<int64_t, CamState>& clones,
                               const Eigen::Isometry3d& T_C1_C0);

/// Triangulates the views; on kOk writes the world position to p_G.
TriangulationResult triangulate(const std::vector<View>& views, const TriangulationParams& params,
                                Eigen::Vector3d& p_G);

}  // namespace lmsckf::msckf
