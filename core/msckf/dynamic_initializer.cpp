#include "msckf/dynamic_initializer.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "common/math.h"
#include "msckf/initialization.h"

namespace lmsckf::msckf {

namespace {

// Unknowns of the alignment, all in I0 (the IMU frame at the first frame of the window).
struct Params {
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();  // velocity at the first frame
  Eigen::Vector3d g = Eigen::Vector3d::Zero();   // gravity
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
};

// Which blocks are estimated: b_g (3), v0 (3, always), g (3 free or 2 on the sphere |g| = const), b_a (3).
struct Mode {
  bool bg = false, ba = true, sphere = false;
  int dim() const { return (bg ? 3 : 0) + 3 + (sphere ? 2 : 3) + (ba ? 3 : 0); }
};

Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& g) {
  const Eigen::Vector3d n = g.normalized();
  int axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d a = (Eigen::Vector3d::Unit(axis) - n(axis) * n).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B << a, n.cross(a);
  return B;
}

Params retract(const Params& p, const Eigen::VectorXd& d, const Mode& m) {
  Params q = p;
  int i = 0;
  if (m.bg) q.b_g += d.segment<3>(i), i += 3;
  q.v0 += d.segment<3>(i), i += 3;
  if (m.sphere) {
    q.g = p.g.norm() * (p.g + tangentBasis(p.g) * d.segment<2>(i)).normalized();
    i += 2;
  } else {
    q.g += d.segment<3>(i), i += 3;
  }
  if (m.ba) q.b_a += d.segment<3>(i);
  return q;
}

struct Preintegrated {
  std::vector<Eigen::Matrix3d> R;            // R_I0_Ik
  std::vector<Eigen::Vector3d> alpha, beta;  // double / single integral of R_I0_I (a_m - b_a)
};

struct Track {
  std::vector<std::pair<int, const StereoPoint*>> obs;  // (frame index in the window, point)
};

// The window's data, fixed during the solve.
struct Problem {
  std::vector<ImuSample> grid;  // IMU samples from the first to the last frame, frame stamps included
  std::vector<int> frame_at;    // grid index of each frame
  std::vector<double> t_s;      // frame time since the first frame
  std::vector<int64_t> frame_t_ns;
  std::vector<Track> tracks;
  Eigen::Matrix3d R_I_C0;
  Eigen::Vector3d p_I_C0;
  bool prior = false;  // b_g prior from the corrector
  Eigen::Vector3d prior_b_g = Eigen::Vector3d::Zero();
  Eigen::Matrix3d prior_L = Eigen::Matrix3d::Identity();  // whitening of the prior, L^T L = C^-1
  double ba_prior_sigma = 0.1;  // b_a ~ N(0, sigma^2): 1 s rarely observes it, the prior keeps it honest

  Preintegrated preintegrate(const Eigen::Vector3d& b_g, const Eigen::Vector3d& b_a) const {
    Preintegrated out;
    out.R.resize(frame_at.size());
    out.alpha.resize(frame_at.size());
    out.beta.resize(frame_at.size());
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), beta = Eigen::Vector3d::Zero();
    size_t k = 0;
    for (size_t i = 0; i < grid.size(); ++i) {
      while (k < frame_at.size() && frame_at[k] == static_cast<int>(i)) {
        out.R[k] = R;
        out.alpha[k] = alpha;
        out.beta[k] = beta;
        ++k;
      }
      if (i + 1 == grid.size()) break;
      const double dt = toSeconds(grid[i + 1].t_ns - grid[i].t_ns);
      const Eigen::Vector3d w = 0.5 * (grid[i].gyro_radps + grid[i + 1].gyro_radps) - b_g;
      const Eigen::Matrix3d R1 = R * expSO3(w * dt);
      const Eigen::Vector3d a = 0.5 * (R * (grid[i].acc_mps2 - b_a) + R1 * (grid[i + 1].acc_mps2 - b_a));
      alpha += beta * dt + 0.5 * a * dt * dt;
      beta += a * dt;
      R = R1;
    }
    return out;
  }

  // Observation rows, then 3 rows of the b_g prior and 3 of the b_a prior (zero when not in use).
  int rows() const {
    int n = 6;
    for (const Track& t : tracks) n += 3 * static_cast<int>(t.obs.size());
    return n;
  }

  // Whitened residuals with the feature positions eliminated (their weighted-mean optimum); per observation
  // norms into `norms` (one vector per track) when given.
  Eigen::VectorXd residual(const Params& p, const Mode& m, std::vector<std::vector<double>>* norms) const {
    const Preintegrated pre = preintegrate(p.b_g, p.b_a);
    Eigen::VectorXd e(rows());
    int r = 0;
    if (norms) norms->assign(tracks.size(), {});
    std::vector<Eigen::Vector3d> y;
    std::vector<Eigen::Matrix3d> W;
    for (size_t f = 0; f < tracks.size(); ++f) {
      const Track& tr = tracks[f];
      y.resize(tr.obs.size());
      W.resize(tr.obs.size());
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (size_t j = 0; j < tr.obs.size(); ++j) {
        const int k = tr.obs[j].first;
        const StereoPoint& sp = *tr.obs[j].second;
        const double t = t_s[k];
        const Eigen::Vector3d p_k = p.v0 * t + 0.5 * p.g * t * t + pre.alpha[k];
        const Eigen::Matrix3d R_I0_C = pre.R[k] * R_I_C0;
        y[j] = p_k + pre.R[k] * (R_I_C0 * sp.p_C0 + p_I_C0);
        W[j] = sp.W_C0 * R_I0_C.transpose();
        const Eigen::Matrix3d L = W[j].transpose() * W[j];
        A += L;
        b += L * y[j];
      }
      const Eigen::Vector3d p_f = A.ldlt().solve(b);
      for (size_t j = 0; j < tr.obs.size(); ++j) {
        e.segment<3>(r) = W[j] * (y[j] - p_f);
        if (norms) (*norms)[f].push_back(e.segment<3>(r).norm());
        r += 3;
      }
    }
    e.segment<3>(r) = (prior && m.bg) ? Eigen::Vector3d(prior_L * (p.b_g - prior_b_g)) : Eigen::Vector3d::Zero();
    e.segment<3>(r + 3) = m.ba ? Eigen::Vector3d(p.b_a / ba_prior_sigma) : Eigen::Vector3d::Zero();
    return e;
  }

  Eigen::MatrixXd jacobian(const Params& p, const Mode& m, const Eigen::VectorXd& e0) const {
    const int n = m.dim();
    Eigen::MatrixXd J(e0.size(), n);
    for (int i = 0; i < n; ++i) {
      // v0, g and b_a enter linearly: a larger step is exact and avoids round-off; b_g through rotations.
      const double h = (m.bg && i < 3) ? 1e-6 : 1e-3;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      d(i) = h;
      J.col(i) = (residual(retract(p, d, m), m, nullptr) - e0) / h;
    }
    return J;
  }

  // Gauss-Newton with step halving; returns the iterations used.
  int solve(Params& p, const Mode& m, int max_iterations) const {
    Eigen::VectorXd e = residual(p, m, nullptr);
    double cost = e.squaredNorm();
    int it = 0;
    for (; it < max_iterations; ++it) {
      const Eigen::MatrixXd J = jacobian(p, m, e);
      const Eigen::MatrixXd H = J.transpose() * J;
      const Eigen::VectorXd d = H.ldlt().solve(-J.transpose() * e);
      if (!d.allFinite()) break;
      double step = 1.0;
      bool improved = false;
      for (int h = 0; h < 6; ++h, step *= 0.5) {
        const Params q = retract(p, step * d, m);
        const Eigen::VectorXd eq = residual(q, m, nullptr);
        if (eq.squaredNorm() < cost) {
          p = q;
          e = eq;
          const double old = cost;
          cost = eq.squaredNorm();
          improved = (old - cost) > 1e-9 * old;
          break;
        }
      }
      if (!improved) break;
    }
    return it + 1;
  }
};

// The world-frame state at the newest frame for parameters p (see DynamicInitializer::solve).
struct WorldState {
  Eigen::Matrix3d R_G_I = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero(), p_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_G_anchor = Eigen::Vector3d::Zero();  // the IMU at the anchor's frame (rotation centre of yaw)
};

WorldState worldState(const Problem& pr, const Params& p, const std::optional<WorldAnchor>& anchor, int anchor_k,
                      int out_k) {
  const Preintegrated pre = pr.preintegrate(p.b_g, p.b_a);
  const int N = out_k;
  const double T = pr.t_s[N];
  const Eigen::Matrix3d R_N = pre.R[N];
  const Eigen::Vector3d p_N = p.v0 * T + 0.5 * p.g * T * T + pre.alpha[N];
  const Eigen::Vector3d v_N = p.v0 + p.g * T + pre.beta[N];
  const Eigen::Vector3d up_I0 = -p.g.normalized();
  Eigen::Matrix3d R_G_I0;
  Eigen::Vector3d p_G_I0;
  WorldState w;
  if (!anchor) {
    // Static initialization's convention at the newest frame: yaw from gravityAlignedOrientation, origin there.
    const Eigen::Matrix3d R_IN_G = gravityAlignedOrientation(R_N.transpose() * up_I0).toRotationMatrix();
    R_G_I0 = R_IN_G.transpose() * R_N.transpose();
    p_G_I0 = -R_G_I0 * p_N;
  } else {
    const int k = anchor_k >= 0 ? anchor_k : N;
    const double t = pr.t_s[k];
    const Eigen::Vector3d p_k = p.v0 * t + 0.5 * p.g * t * t + pre.alpha[k];
    const Eigen::Matrix3d R_G_I0_any = gravityAlignedOrientation(up_I0).toRotationMatrix().transpose();
    const Eigen::Matrix3d M = anchor->R_G_I * (R_G_I0_any * pre.R[k]).transpose();  // a rotation about z
    const double yaw = std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1));
    R_G_I0 = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_G_I0_any;
    p_G_I0 = anchor->p_G_I - R_G_I0 * p_k;
    w.p_G_anchor = anchor->p_G_I;
  }
  w.R_G_I = R_G_I0 * R_N;
  w.v_G = R_G_I0 * v_N;
  w.p_G = p_G_I0 + R_G_I0 * p_N;
  return w;
}

// [dtheta (JPL local, I), b_g, v_G, b_a, p_G]: the first 15 rows of the filter's error state.
Eigen::Matrix<double, 15, 1> stateDifference(const WorldState& a, const Params& pa, const WorldState& b,
                                             const Params& pb) {
  Eigen::Matrix<double, 15, 1> d;
  // R_I_G = (I - [dtheta]x) R_hat  =>  dtheta = -log(R_I_G R_hat^T).
  d.segment<3>(kTheta) = -logSO3(a.R_G_I.transpose() * b.R_G_I);
  d.segment<3>(kBg) = pa.b_g - pb.b_g;
  d.segment<3>(kVel) = a.v_G - b.v_G;
  d.segment<3>(kBa) = pa.b_a - pb.b_a;
  d.segment<3>(kPos) = a.p_G - b.p_G;
  return d;
}

double conditionNumber(const Eigen::MatrixXd& H) {
  const Eigen::VectorXd s = H.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Hn = s.asDiagonal() * H * s.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hn, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().maxCoeff();
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

std::string DynamicInitResult::summary() const {
  std::ostringstream os;
  os.precision(3);
  os << frames << " frames, " << features << " tracks, rms " << residual_rms << ", cond " << condition
     << ", acc excitation " << acc_excitation_mps2 << " m/s^2, rotation " << rotation_rad << " rad, b_a "
     << (acc_bias_estimated ? "estimated" : "from its prior");
  if (constant_velocity) os << ", nearly constant velocity";
  if (anchor_outside) os << ", anchor outside the window";
  return os.str();
}

DynamicInitializer::DynamicInitializer(const MsckfConfig& config, double sigma_norm, const Eigen::Isometry3d& T_C1_C0,
                                       const Eigen::Isometry3d& T_C0_I)
    : config_(config), sigma_norm_(sigma_norm), T_C1_C0_(T_C1_C0), T_C0_I_(T_C0_I) {}

bool DynamicInitializer::triangulateStereo(const FeatureObservation& o, StereoPoint& out) const {
  if (!o.has_cam1 || !o.xy0_norm.allFinite() || !o.xy1_norm.allFinite()) return false;
  // Depth d along the cam0 ray r0 = (x0, y0, 1): p_C1 = R r0 d + t must project to xy1 (two linear equations).
  const Eigen::Vector3d r0(o.xy0_norm.x(), o.xy0_norm.y(), 1.0);
  const Eigen::Vector3d a = T_C1_C0_.linear() * r0, t = T_C1_C0_.translation();
  const Eigen::Vector2d c(a.x() - o.xy1_norm.x() * a.z(), a.y() - o.xy1_norm.y() * a.z());
  const Eigen::Vector2d b(o.xy1_norm.x() * t.z() - t.x(), o.xy1_norm.y() * t.z() - t.y());
  if (c.squaredNorm() < 1e-18) return false;
  const double z = c.dot(b) / c.squaredNorm();
  if (!(z > 0.1 && z < config_.dynamic_init.max_depth_m)) return false;
  const Eigen::Vector3d p1 = a * z + t;
  if (p1.z() <= 0.0 || (p1.head<2>() / p1.z() - o.xy1_norm).norm() > 5.0 * sigma_norm_) return false;
  const double baseline = t.norm();
  const double s_lat = sigma_norm_ * z * r0.norm();
  const double s_along = std::sqrt(2.0) * sigma_norm_ * z * z / baseline * r0.norm();
  const Eigen::Vector3d n = r0.normalized();
  out.id = o.id;
  out.p_C0 = r0 * z;
  out.W_C0 = (Eigen::Matrix3d::Identity() - n * n.transpose()) / s_lat + n * n.transpose() / s_along;
  return true;
}

void DynamicInitializer::addFrame(const FeatureFrame& frame) {
  InitFrame f;
  f.t_ns = frame.t_ns;
  for (const FeatureObservation& o : frame.features) {
    StereoPoint p;
    if (triangulateStereo(o, p)) f.points.push_back(p);
  }
  frames_.push_back(std::move(f));
  const int64_t keep = frame.t_ns - toNanoseconds(config_.dynamic_init.window_s + 0.5);
  while (!frames_.empty() && frames_.front().t_ns < keep) frames_.pop_front();
}

DynamicInitResult DynamicInitializer::solve(const ImuBuffer& imu, const std::optional<GyroBiasEstimate>& bias,
                                            const std::optional<WorldAnchor>& anchor,
                                            const ImuState& extrinsics) const {
  const DynamicInitConfig& c = config_.dynamic_init;
  DynamicInitResult res;
  auto refuse = [&](const std::string& why) {
    res.ok = false;
    res.reason = why;
    return res;
  };
  if (frames_.empty()) return refuse("no stereo frames yet");
  const int64_t t_end = frames_.back().t_ns;
  // Frames of the window (a 2 ms tolerance keeps the frame exactly window_s old).
  std::vector<const InitFrame*> win;
  for (const InitFrame& f : frames_)
    if (f.t_ns >= t_end - toNanoseconds(c.window_s) - 2000000) win.push_back(&f);
  res.frames = static_cast<int>(win.size());
  if (res.frames < c.min_frames)
    return refuse("too few frames in the window (" + std::to_string(res.frames) + " < " + std::to_string(c.min_frames) +
                  ")");
  if (toSeconds(t_end - win.front()->t_ns) < 0.8 * c.window_s) return refuse("window shorter than window_s");
  const int64_t t0 = win.front()->t_ns;
  if (imu.empty() || imu.front().t_ns > t0 || imu.back().t_ns < t_end - toNanoseconds(0.01))
    return refuse("IMU does not cover the window");
  // A hole in the IMU (a stalled driver, a vanished replay) would be bridged by interpolation in the
  // preintegration below: refuse until the window is past it.
  const int64_t imu_gap_ns = imu.longestSpacingNs(t0, t_end);
  if (imu_gap_ns > toNanoseconds(config_.max_imu_extrapolation_s)) {
    std::ostringstream os;
    os << "IMU gap of " << toSeconds(imu_gap_ns) << " s in the window (> max_imu_extrapolation_s "
       << config_.max_imu_extrapolation_s << ")";
    return refuse(os.str());
  }

  Problem pr;
  const Eigen::Isometry3d T_I_C0 = T_C0_I_.inverse();
  pr.R_I_C0 = T_I_C0.linear();
  pr.p_I_C0 = T_I_C0.translation();
  // IMU grid: the samples inside the window plus the (interpolated) frame stamps.
  std::vector<int64_t> stamps;
  for (const InitFrame* f : win) stamps.push_back(f->t_ns);
  for (const ImuSample& s : imu)
    if (s.t_ns > t0 && s.t_ns < t_end) stamps.push_back(s.t_ns);
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  for (const int64_t t : stamps) pr.grid.push_back(imu.sampleAt(t));
  for (const InitFrame* f : win) {
    pr.frame_at.push_back(static_cast<int>(std::lower_bound(stamps.begin(), stamps.end(), f->t_ns) - stamps.begin()));
    pr.t_s.push_back(toSeconds(f->t_ns - t0));
    pr.frame_t_ns.push_back(f->t_ns);
  }
  // Tracks seen in at least min_observations frames.
  std::map<uint64_t, Track> by_id;
  for (size_t k = 0; k < win.size(); ++k)
    for (const StereoPoint& p : win[k]->points) by_id[p.id].obs.push_back({static_cast<int>(k), &p});
  for (auto& kv : by_id)
    if (static_cast<int>(kv.second.obs.size()) >= c.min_observations) pr.tracks.push_back(std::move(kv.second));

  Params p;
  if (bias && bias->valid) {
    p.b_g = bias->bias_radps;
    pr.prior = true;
    pr.prior_b_g = bias->bias_radps;
    const Eigen::Matrix3d C = config_.gyro_bias_cov_scale * bias->covariance_radps2;
    pr.prior_L = Eigen::Matrix3d(C.llt().matrixL()).inverse();
  }

  pr.ba_prior_sigma = c.acc_bias_prior_sigma_mps2;
  // Stage 1: linear in (v0, g) at the start value of b_g and b_a = 0 (with b_a free, g and b_a are nearly
  // collinear over 1 s); tracks with an outlying view are dropped.
  Mode m;
  m.ba = false;
  auto dropOutliers = [&](const Params& q, const Mode& mm) {
    std::vector<std::vector<double>> norms;
    pr.residual(q, mm, &norms);
    std::vector<Track> kept;
    for (size_t f = 0; f < pr.tracks.size(); ++f)
      if (*std::max_element(norms[f].begin(), norms[f].end()) <= c.outlier_sigma)
        kept.push_back(std::move(pr.tracks[f]));
    const bool changed = kept.size() != pr.tracks.size();
    pr.tracks = std::move(kept);
    return changed;
  };
  auto enoughTracks = [&] {
    res.features = static_cast<int>(pr.tracks.size());
    return res.features >= c.min_features;
  };
  if (!enoughTracks())
    return refuse("too few tracks (" + std::to_string(res.features) + " seen in >= " +
                  std::to_string(c.min_observations) + " frames, need " + std::to_string(c.min_features) + ")");
  for (int round = 0; round < 3; ++round) {
    Params q = p;
    pr.solve(q, m, 2);
    if (!dropOutliers(q, m)) break;
    if (!enoughTracks()) return refuse("too few tracks after outlier removal (" + std::to_string(res.features) + ")");
  }
  pr.solve(p, m, 2);
  res.gravity_error_mps2 = std::fabs(p.g.norm() - config_.gravity_mps2);
  if (!p.g.allFinite() || res.gravity_error_mps2 > c.max_gravity_error_mps2) {
    std::ostringstream os;
    os << "linear alignment: |g| = " << p.g.norm() << " m/s^2, off by more than " << c.max_gravity_error_mps2;
    return refuse(os.str());
  }

  // Excitation: spread of the world-frame acceleration (specific force rotated into I0, averaged over each
  // frame interval so that the accelerometer's white noise does not count as motion) and total rotation.
  {
    const Preintegrated pre = pr.preintegrate(p.b_g, p.b_a);
    std::vector<Eigen::Vector3d> acc;
    for (size_t k = 0; k + 1 < pre.R.size(); ++k) {
      const double dt = pr.t_s[k + 1] - pr.t_s[k];
      if (dt > 0.0) acc.push_back((pre.beta[k + 1] - pre.beta[k]) / dt);
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& a : acc) mean += a;
    mean /= static_cast<double>(std::max<size_t>(acc.size(), 1));
    double ss = 0.0;
    for (const auto& a : acc) ss += (a - mean).squaredNorm();
    res.acc_excitation_mps2 = std::sqrt(ss / static_cast<double>(std::max<size_t>(acc.size(), 1)));
    res.rotation_rad = logSO3(pre.R.back()).norm();
  }
  res.constant_velocity = res.acc_excitation_mps2 < c.min_acc_excitation_mps2;

  // Stage 2: Gauss-Newton over b_g, v0, g on the sphere and b_a (with its prior: where the window does not
  // observe b_a, the covariance of v and g carries the ambiguity instead of a fixed b_a = 0 hiding it).
  p.g = config_.gravity_mps2 * p.g.normalized();
  m.bg = true;
  m.sphere = true;
  m.ba = true;
  res.iterations = pr.solve(p, m, c.max_iterations);
  const Eigen::VectorXd e = pr.residual(p, m, nullptr);
  const Eigen::MatrixXd Jp = pr.jacobian(p, m, e);
  const Eigen::MatrixXd H = Jp.transpose() * Jp;
  res.observations = 0;
  for (const Track& t : pr.tracks) res.observations += static_cast<int>(t.obs.size());
  const int dof = 3 * res.observations - 3 * res.features + (pr.prior ? 3 : 0) + 3 - m.dim();
  if (dof <= 0) return refuse("no redundancy");
  res.residual_rms = std::sqrt(e.squaredNorm() / dof);
  res.condition = conditionNumber(H);
  std::ostringstream why;
  if (!(res.residual_rms <= c.max_residual_rms))
    why << "residual rms " << res.residual_rms << " > " << c.max_residual_rms << "; ";
  if (!(res.condition <= c.max_condition)) why << "condition " << res.condition << " > " << c.max_condition << "; ";
  // Covariance of the parameters: the observations' information deflated by the fit and by covariance_scale
  // (their errors are correlated in time), the priors' (the last 6 rows: b_g, b_a) as they are; inflating
  // those too would widen b_a beyond its prior where the window does not observe it.
  const int n_data = static_cast<int>(e.size()) - 6;
  const Eigen::MatrixXd H_data = Jp.topRows(n_data).transpose() * Jp.topRows(n_data);
  const Eigen::MatrixXd H_prior = Jp.bottomRows(6).transpose() * Jp.bottomRows(6);
  const double inflate = c.covariance_scale * std::max(1.0, res.residual_rms * res.residual_rms);
  const Eigen::MatrixXd Sigma = (H_data / inflate + H_prior).inverse();
  const double s_bg = std::sqrt(Sigma.diagonal().head<3>().maxCoeff());
  if (!(s_bg <= c.max_gyro_bias_sigma_radps)) why << "gyro bias sigma " << s_bg << " rad/s; ";
  // b_a counts as estimated when the data, not the prior, sets it (posterior sigma below half the prior's).
  const Eigen::MatrixXd H_inv = H.inverse();
  res.acc_bias_estimated = std::sqrt(H_inv.diagonal().tail<3>().maxCoeff()) < 0.5 * c.acc_bias_prior_sigma_mps2;

  // The world state at the newest frame and its covariance J Sigma J^T (numerical J).
  int anchor_k = -1;
  if (anchor)
    for (size_t k = 0; k < pr.frame_t_ns.size(); ++k)
      if (pr.frame_t_ns[k] == anchor->t_ns) anchor_k = static_cast<int>(k);
  res.anchored = anchor && anchor_k >= 0;
  res.anchor_outside = anchor && anchor_k < 0;
  // The state at the window's first frame (the filter then runs through the window) or at the newest.
  const int out_k = (c.replay_window && !anchor) ? 0 : static_cast<int>(pr.t_s.size()) - 1;
  const WorldState w = worldState(pr, p, anchor, anchor_k, out_k);
  const int n = m.dim();
  Eigen::Matrix<double, 15, Eigen::Dynamic> Js(15, n);
  for (int i = 0; i < n; ++i) {
    const double h = (i < 3) ? 1e-6 : 1e-5;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d(i) = h;
    const Params q = retract(p, d, m);
    Js.col(i) = stateDifference(worldState(pr, q, anchor, anchor_k, out_k), q, w, p) / h;
  }
  Eigen::Matrix<double, 15, 15> Ps = Js * Sigma * Js.transpose();
  // Yaw (about G's z, through the anchor's position): the world definition's own sigma.
  const double yaw_sigma =
      anchor ? std::max(anchor->yaw_sigma_rad, config_.init_sigma_yaw_rad) : config_.init_sigma_yaw_rad;
  Eigen::Matrix<double, 15, 1> jy = Eigen::Matrix<double, 15, 1>::Zero();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  jy.segment<3>(kTheta) = w.R_G_I.transpose() * z;
  jy.segment<3>(kVel) = z.cross(w.v_G);
  jy.segment<3>(kPos) = z.cross(w.p_G - w.p_G_anchor);
  Ps += yaw_sigma * yaw_sigma * jy * jy.transpose();
  auto sq = [](double v) { return v * v; };
  Ps.block<3, 3>(kPos, kPos).diagonal().array() += sq(config_.init_sigma_position_m);
  if (anchor) Ps.block<3, 3>(kPos, kPos) += anchor->P_pos;
  // Orientation sigma orthogonal to yaw = the tilt.
  const Eigen::Matrix3d R_I_G = w.R_G_I.transpose();
  const Eigen::Matrix3d P_th_G = R_I_G.transpose() * Ps.block<3, 3>(kTheta, kTheta) * R_I_G;
  const double s_tilt = std::sqrt(std::max(P_th_G(0, 0), P_th_G(1, 1)));
  const double s_v = std::sqrt(Ps.block<3, 3>(kVel, kVel).diagonal().maxCoeff());
  if (!(s_tilt <= c.max_tilt_sigma_rad)) why << "tilt sigma " << s_tilt << " rad; ";
  if (!(s_v <= c.max_velocity_sigma_mps)) why << "velocity sigma " << s_v << " m/s; ";
  res.speed_mps = w.v_G.norm();
  // Still is constant velocity too: only a moving one is refused when so configured.
  if (res.constant_velocity && c.refuse_constant_velocity && res.speed_mps > c.max_still_speed_mps)
    why << "nearly constant velocity (acc excitation " << res.acc_excitation_mps2 << " < " << c.min_acc_excitation_mps2
        << " m/s^2, speed " << res.speed_mps << " m/s); ";
  if (!why.str().empty()) return refuse("refused: " + why.str());

  res.imu = ImuState();
  res.imu.t_ns = pr.frame_t_ns[out_k];
  res.imu.q_C0_I = extrinsics.q_C0_I;
  res.imu.p_I_C0 = extrinsics.p_I_C0;
  res.imu.q_I_G = JplQuaternion::fromRotationMatrix(R_I_G);
  res.imu.b_g = p.b_g;
  res.imu.b_a = p.b_a;
  res.imu.v_G_I = w.v_G;
  res.imu.p_G_I = w.p_G;
  res.imu.q_I_G_null = res.imu.q_I_G;
  res.imu.v_G_I_null = res.imu.v_G_I;
  res.imu.p_G_I_null = res.imu.p_G_I;
  res.P = Eigen::MatrixXd::Zero(kImuDim, kImuDim);
  res.P.topLeftCorner<15, 15>() = 0.5 * (Ps + Ps.transpose());
  if (config_.estimate_extrinsics) {
    res.P.block<3, 3>(kThetaExt, kThetaExt).diagonal().setConstant(sq(config_.extrinsic_rotation_sigma_rad));
    res.P.block<3, 3>(kPosExt, kPosExt).diagonal().setConstant(sq(config_.extrinsic_translation_sigma_m));
  }
  res.ok = true;
  std::ostringstream flags;
  if (res.constant_velocity) flags << "nearly constant velocity; ";
  if (!res.acc_bias_estimated) flags << "b_a not observable in the window (kept at its prior); ";
  if (res.anchor_outside) flags << "anchor outside the window: yaw and position carried over as they were; ";
  res.reason = flags.str();
  return res;
}

}  // namespace lmsckf::msckf
