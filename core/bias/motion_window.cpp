#include "bias/motion_window.h"

#include <algorithm>

namespace lmsckf::bias {

MotionWindow::MotionWindow(std::size_t rest_n, std::size_t lowpass_n, double nominal_dt_s)
    : lowpass_n_(std::max<std::size_t>(lowpass_n, 1)),
      nominal_dt_s_(nominal_dt_s),
      samples_(std::max(rest_n + 1, 2 * lowpass_n_)) {}  // +1: a full rest window despite stamp jitter

void MotionWindow::push(const ImuSample& s) {
  samples_.add(s);

  const std::size_t n_all = samples_.size();
  MotionStats st;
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
