// The observability constraint keeps the four unobservable directions
// (global position 3 + yaw about gravity 1) unobservable: with the first
// estimates N_k of the null space (Hesch et al. 2014, eq. 20),
//   Phi_k N_k = N_k+1   (propagation)   and   H_k N_k = 0   (update),
// after the filter has run (updates have moved the estimates away from the
// first estimates). Without OC both relations fail: spurious yaw information.
#include <gtest/gtest.h>

#include "common/math.h"
#include "dataset/calibration.h"
#include "msckf/estimator.h"
#include "msckf/update.h"
#include "sim.h"

namespace lmsckf::msckf {
namespace {

// N (21 x 4) of the IMU block at the first estimates: translation, yaw.
Eigen::Matrix<double, kImuDim, 4> imuNullSpace(const ImuState& s, const Eigen::Vector3d& g) {
  Eigen::Matrix<double, kImuDim, 4> N = Eigen::Matrix<double, kImuDim, 4>::Zero();
  N.block<3, 3>(kPos, 0).setIdentity();
  N.block<3, 1>(kTheta, 3) = s.q_I_G_null.toRotationMatrix() * g;
  N.block<3, 1>(kVel, 3) = -skew(s.v_G_I_null) * g;
  N.block<3, 1>(kPos, 3) = -skew(s.p_G_I_null) * g;
  return N;
}

// N (6k x 4) of the clones at their first estimates.
Eigen::MatrixXd cloneNullSpace(const FilterState& x, const std::vector<int64_t>& ids, const Eigen::Vector3d& g) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(kCloneDim * static_cast<int>(ids.size()), 4);
  for (size_t k = 0; k < ids.size(); ++k) {
    const CamState& c = x.clones.at(ids[k]);
    const int r = kCloneDim * static_cast<int>(k);
    N.block<3, 3>(r + 3, 0).setIdentity();
    N.block<3, 1>(r, 3) = c.q_C0_G_null.toRotationMatrix() * g;
    N.block<3, 1>(r + 3, 3) = -skew(c.p_G_C0_null) * g;
  }
  return N;
}

struct Residuals {
  double phi = 0.0;  ///< max |Phi N_k - N_k+1| / |N|
  double h = 0.0;    ///< max |H N| / (|H| |N|)
};

Residuals measure(bool oc) {
  test::SimConfig sc;
  sc.duration_s = 4.0;
  const test::Simulator sim(sc, eurocDefaultCalibration());
  MsckfConfig cfg;
  cfg.observability_constraint = oc;
  Estimator est(eurocDefaultCalibration(), cfg);
  size_t k = 0;
  while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[0].t_ns) est.addImu(sim.imu[k++]);
  ImuState s0;
  s0.t_ns = sim.frames[0].t_ns;
  s0.q_I_G = JplQuaternion::fromRotationMatrix(sim.frame_truth[0].R_G_I.transpose());
  s0.p_G_I = sim.frame_truth[0].p_G_I;
  s0.v_G_I = sim.frame_truth[0].v_G_I;
  est.initializeAt(s0);
  const Eigen::Vector3d g = sim.gravity();
  Residuals res;
  for (size_t i = 0; i < sim.frames.size(); ++i) {
    while (k < sim.imu.size() && sim.imu[k].t_ns <= sim.frames[i].t_ns) est.addImu(sim.imu[k++]);
    est.addFeatures(sim.frames[i]);
    if (i < 30) continue;  // let updates move the estimates away from the first estimates
    // Propagation: one IMU step from the filter's state.
    FilterState x = est.filterState();
    const Eigen::Matrix<double, kImuDim, 4> N0 = imuNullSpace(x.imu, g);
    ImuSample a = sim.imu[k - 1], b = sim.imu[k];
    a.t_ns = x.imu.t_ns;
    const Matrix21d Phi =
        propagate(x, a, b, imuNoiseFrom(eurocDefaultCalibration().imu, cfg), g, cfg.observability_constraint);
    const Eigen::Matrix<double, kImuDim, 4> N1 = imuNullSpace(x.imu, g);
    res.phi = std::max(res.phi, (Phi * N0 - N1).norm() / N1.norm());
    // Update: a feature seen in every clone of the window, at its true position.
    const FilterState& xs = est.filterState();
    std::vector<int64_t> ids;
    Feature f;
    f.id = 1;
    for (const auto& kv : xs.clones) {
      ids.push_back(kv.first);
      StereoObservation z;  // the observation value does not enter H
      z.has_cam1 = true;
      f.observations[kv.first] = z;
    }
    // Put the landmark in front of the middle clone, 4 m away.
    const CamState& mid = xs.clones.at(ids[ids.size() / 2]);
    f.p_G = mid.p_G_C0 + mid.R_C0_G().transpose() * Eigen::Vector3d(0.2, 0.1, 4.0);
    FeatureJacobian fj;
    if (!featureJacobian(f, xs, ids, est.T_C1_C0(), oc, g, fj)) continue;
    const Eigen::MatrixXd N = cloneNullSpace(xs, ids, g);
    res.h = std::max(res.h, (fj.H * N).norm() / (fj.H.norm() * N.norm()));
  }
  return res;
}

TEST(MsckfObservability, OcKeepsPositionAndYawUnobservable) {
  const Residuals with_oc = measure(true);
  const Residuals without = measure(false);
  std::printf("|Phi N_k - N_k+1|/|N|: OC %.2e, plain %.2e;  |H N|/(|H||N|): OC %.2e, plain %.2e\n", with_oc.phi,
              without.phi, with_oc.h, without.h);
  EXPECT_LT(with_oc.phi, 1e-9);
  EXPECT_LT(with_oc.h, 1e-9);
  // Without the constraint the filter gains (spurious) information along yaw.
  EXPECT_GT(without.phi, 100.0 * std::max(with_oc.phi, 1e-12));
  EXPECT_GT(without.h, 1e-6);
}

}  // namespace
}  // namespace lmsckf::msckf
