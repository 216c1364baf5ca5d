#pragma once
// A timestamped trajectory of body poses T_W_B, the common input of every
// evaluation step (estimate and ground truth alike).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "dataset/ground_truth.h"

namespace lmsckf::eval {

/// T_W_B at one time.
struct StampedPose {
  int64_t t_ns = 0;                                                    ///< ns
  Eigen::Vector3d p_W_B = Eigen::Vector3d::Zero();                     ///< m
  Eigen::Quaterniond q_W_B_hamilton = Eigen::Quaterniond::Identity();  ///< Hamilton: v_W = q * v_B
};

/// Strictly increasing in t_ns.
using Trajectory = std::vector<StampedPose>;

/// The ground truth's poses (orientations normalized), in its order.
Trajectory fromGroundTruth(const GroundTruth& gt);

/// Loads a trajectory from a TUM file, a EuRoC ground-truth CSV, or a EuRoC
/// dataset folder (DIR/mav0/state_groundtruth_estimate0/data.csv or
/// DIR/state_groundtruth_estimate0/data.csv). Throws InputError naming the
/// path when nothing usable is there or the file is malformed.
Trajectory loadTrajectory(const std::string& file_or_dir);

/// Throws InputError(source, ...) unless stamps strictly increase and every
/// value is finite.
void checkTrajectory(const Trajectory& trajectory, const std::string& source);

}  // namespace lmsckf::eval
