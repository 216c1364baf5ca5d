#include "bias/motion_window.h"

#include <algorithm>
#include <cmath>

namespace lmsckf::bias {

MotionWindow::MotionWindow(std::size_t static_n, std::size_t lowpass_n, double nominal_dt_s)
    : static_n_(std::max<std::size_t>(static_n, 2)),
      lowpass_n_(std::max<std::size_t>(lowpass_n, 1)),
      nominal_dt_s_(nominal_dt_s),
      samples_(std::max(static_n_, 2 * lowpass_n_)) {}

void MotionWindow::push(const ImuSample& s) {
  samples_.add(s);

  const std::size_t n_all = samples_.size();
  MotionStats st;
  // Static window: the last min(static_n, n_all) samples.
  const std::size_t n = std::min(static_n_, n_all);
  st.full = (n_all >= static_n_);
  Eigen::Vector3d gs = Eigen::Vector3d::Zero(), gq = Eigen::Vector3d::Zero();
  Eigen::Vector3d as = Eigen::Vector3d::Zero(), aq = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_first = Eigen::Vector3d::Zero(), a_second = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const ImuSample& x = samples_[n_all - n + i];
    gs += x.gyro_radps;
    gq += x.gyro_radps.cwiseAbs2();
    as += x.acc_mps2;
    aq += x.acc_mps2.cwiseAbs2();
    (i < n / 2 ? a_first : a_second) += x.acc_mps2;
  }
  const double inv = 1.0 / static_cast<double>(n);
  st.gyro_mean_radps = gs * inv;
  st.gyro_std_radps = (gq * inv - st.gyro_mean_radps.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d a_mean = as * inv;
  st.acc_mean_mps2 = a_mean;
  st.acc_std_mps2 = (aq * inv - a_mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  if (a_first.norm() > 0 && a_second.norm() > 0) {
    st.tilt_change_rad = std::atan2(a_first.cross(a_second).norm(), a_first.dot(a_second));
  }

  // Low-pass signals: mean of the last lowpass_n samples, and of the
  // lowpass_n before them for the jerk.
  const std::size_t m = std::min(lowpass_n_, n_all);
  Eigen::Vector3d al = Eigen::Vector3d::Zero(), gl = Eigen::Vector3d::Zero();
  for (std::size_t i = n_all - m; i < n_all; ++i) {
    al += samples_[i].acc_mps2;
    gl += samples_[i].gyro_radps;
  }
  st.acc_lp_mps2 = al / static_cast<double>(m);
  st.gyro_lp_radps = gl / static_cast<double>(m);
  if (n_all >= 2 * lowpass_n_) {
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (std::size_t i = n_all - 2 * lowpass_n_; i < n_all - lowpass_n_; ++i) prev += samples_[i].acc_mps2;
    prev /= static_cast<double>(lowpass_n_);
    const double span_s = toSeconds(samples_.back().t_ns - samples_[n_all - lowpass_n_ - 1].t_ns);
    const double dt = span_s > 0 ? span_s : nominal_dt_s_ * static_cast<double>(lowpass_n_);
    st.jerk_lp_mps3 = (st.acc_lp_mps2 - prev).norm() / dt;
  }
  stats_ = st;
}

}  // namespace lmsckf::bias
