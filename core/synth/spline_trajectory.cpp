#include "synth/spline_trajectory.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/math.h"

namespace lmsckf::synth {
namespace {

// Uniform cubic B-spline basis b_j(u) and its u-derivatives (segment uses
// control points i..i+3).
void basis(double u, double b[4], double db[4], double ddb[4]) {
  const double u2 = u * u, u3 = u2 * u, w = 1.0 - u;
  b[0] = w * w * w / 6.0;
  b[1] = (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0;
  b[2] = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0;
  b[3] = u3 / 6.0;
  db[0] = -0.5 * w * w;
  db[1] = 0.5 * (3.0 * u2 - 4.0 * u);
  db[2] = 0.5 * (-3.0 * u2 + 2.0 * u + 1.0);
  db[3] = 0.5 * u2;
  ddb[0] = w;
  ddb[1] = 3.0 * u - 2.0;
  ddb[2] = -3.0 * u + 1.0;
  ddb[3] = u;
}

// Cumulative basis lambda_j = sum_{k>=j} b_k, j = 1..3 (index 0 unused).
void cumulativeBasis(double u, double l[4], double dl[4], double ddl[4]) {
  double b[4], db[4], ddb[4];
  basis(u, b, db, ddb);
  for (int j = 3; j >= 1; --j) {
    l[j] = b[j] + (j < 3 ? l[j + 1] : 0.0);
    dl[j] = db[j] + (j < 3 ? dl[j + 1] : 0.0);
    ddl[j] = ddb[j] + (j < 3 ? ddl[j + 1] : 0.0);
  }
}

Eigen::Matrix3d slerpR(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb, double a) {
  return Ra * expSO3(a * logSO3(Ra.transpose() * Rb));
}

}  // namespace

SplineTrajectory SplineTrajectory::fit(const std::vector<GroundTruthSample>& samples, double knot_dt_s, int64_t t0_ns,
                                       const std::string& source) {
  if (!(knot_dt_s > 1e-4)) throw InputError(source, "spline knot spacing must be positive");
  const size_t n = samples.size();
  if (n < 2) throw InputError(source, "trajectory has fewer than 2 poses");
  std::vector<double> ts(n);
  for (size_t i = 0; i < n; ++i) {
    ts[i] = static_cast<double>(samples[i].t_ns - t0_ns) * 1e-9;
    if (i > 0 && !(ts[i] > ts[i - 1])) throw InputError(source, "trajectory stamps are not strictly increasing");
  }
  SplineTrajectory s;
  s.knot_dt_s_ = knot_dt_s;
  s.t0_ns_ = t0_ns;
  s.start_s_ = ts.front();
  const int segments = static_cast<int>(std::floor((ts.back() - ts.front()) / knot_dt_s + 1e-9));
  if (segments < 1) throw InputError(source, "trajectory is shorter than one spline knot interval");
  const int m = segments + 3;  // control point k sits at start + (k-1) dt

  // Rotation control points: tangent-space mean of the samples within one
  // knot interval (triangular weights), around the sample nearest the knot.
  s.rot_ctrl_.resize(m);
  for (int k = 0; k < m; ++k) {
    const double tau = s.start_s_ + (k - 1) * knot_dt_s;
    const size_t hi = std::lower_bound(ts.begin(), ts.end(), tau) - ts.begin();
    Eigen::Matrix3d R_near;
    if (hi == 0) {
      R_near = samples.front().q_W_B_hamilton.normalized().toRotationMatrix();
    } else if (hi >= n) {
      R_near = samples.back().q_W_B_hamilton.normalized().toRotationMatrix();
    } else {
      const double a = (tau - ts[hi - 1]) / (ts[hi] - ts[hi - 1]);
      R_near = slerpR(samples[hi - 1].q_W_B_hamilton.normalized().toRotationMatrix(),
                      samples[hi].q_W_B_hamilton.normalized().toRotationMatrix(), a);
    }
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    const size_t lo = std::lower_bound(ts.begin(), ts.end(), tau - knot_dt_s) - ts.begin();
    for (size_t i = lo; i < n && ts[i] <= tau + knot_dt_s; ++i) {
      const double w = 1.0 - std::abs(ts[i] - tau) / knot_dt_s;
      if (w <= 0.0) continue;
      acc += w * logSO3(R_near.transpose() * samples[i].q_W_B_hamilton.normalized().toRotationMatrix());
      wsum += w;
    }
    s.rot_ctrl_[k] = wsum > 0.0 ? Eigen::Matrix3d(R_near * expSO3(acc / wsum)) : R_near;
  }
  s.rot_delta_.assign(m, Eigen::Vector3d::Zero());
  for (int k = 1; k < m; ++k) s.rot_delta_[k] = logSO3(s.rot_ctrl_[k - 1].transpose() * s.rot_ctrl_[k]);

  // Position control points: linear least squares over every sample, with a
  // weak second-difference prior so knots without samples stay defined.
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 3);
  auto addAta = [&](int r, int c, double v) { trip.emplace_back(r, c, v); };
  for (size_t i = 0; i < n; ++i) {
    const double x = (ts[i] - s.start_s_) / knot_dt_s;
    const int seg = std::clamp(static_cast<int>(std::floor(x)), 0, segments - 1);
    const double u = x - seg;
    if (u > 1.0 + 1e-9) continue;
    double b[4], db[4], ddb[4];
    basis(u, b, db, ddb);
    for (int a = 0; a < 4; ++a) {
      rhs.row(seg + a) += b[a] * samples[i].p_W_B.transpose();
      for (int c = 0; c < 4; ++c) addAta(seg + a, seg + c, b[a] * b[c]);
    }
  }
  const double reg = 1e-6;
  for (int k = 1; k + 1 < m; ++k) {
    const int idx[3] = {k - 1, k, k + 1};
    const double c[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a)
      for (int b2 = 0; b2 < 3; ++b2) addAta(idx[a], idx[b2], reg * c[a] * c[b2]);
  }
  for (int k = 0; k < m; ++k) addAta(k, k, 1e-12);
  Eigen::SparseMatrix<double> ata(m, m);
  ata.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(ata);
  if (ldlt.info() != Eigen::Success) throw InputError(source, "spline fit failed (degenerate trajectory)");
  const Eigen::MatrixXd P = ldlt.solve(rhs);
  s.pos_ctrl_.resize(m);
  for (int k = 0; k < m; ++k) s.pos_ctrl_[k] = P.row(k).transpose();
  return s;
}

TrajectoryState SplineTrajectory::evaluate(double t_s) const {
  TrajectoryState st;
  st.t_s = t_s;
  if (pos_ctrl_.size() < 4) return st;
  const int segments = numSegments();
  const double x = std::clamp((t_s - start_s_) / knot_dt_s_, 0.0, static_cast<double>(segments));
  const int seg = std::min(static_cast<int>(std::floor(x)), segments - 1);
  const double u = x - seg;
  const double inv_dt = 1.0 / knot_dt_s_;

  double b[4], db[4], ddb[4];
  basis(u, b, db, ddb);
  for (int j = 0; j < 4; ++j) {
    st.p_W_B += b[j] * pos_ctrl_[seg + j];
    st.v_W_B += db[j] * inv_dt * pos_ctrl_[seg + j];
    st.a_W_B += ddb[j] * inv_dt * inv_dt * pos_ctrl_[seg + j];
  }

  // R = R_seg * prod_j Exp(lambda_j d_j); body rates by the recursion
  // w_j = A_j^T w_{j-1} + dlambda_j d_j, dw_j = A_j^T dw_{j-1} - [dlambda_j d_j]x A_j^T w_{j-1} + ddlambda_j d_j.
  double l[4], dl[4], ddl[4];
  cumulativeBasis(u, l, dl, ddl);
  Eigen::Matrix3d R = rot_ctrl_[seg];
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
  for (int j = 1; j <= 3; ++j) {
    const Eigen::Vector3d& d = rot_delta_[seg + j];
    const Eigen::Matrix3d A = expSO3(l[j] * d);
    const Eigen::Vector3d wd = dl[j] * inv_dt * d;
    const Eigen::Vector3d Atw = A.transpose() * w;
    dw = A.transpose() * dw - wd.cross(Atw) + ddl[j] * inv_dt * inv_dt * d;
    w = Atw + wd;
    R = R * A;
  }
  st.R_W_B = R;
  st.w_B_radps = w;
  st.dw_B_radps2 = dw;
  return st;
}

}  // namespace lmsckf::synth
