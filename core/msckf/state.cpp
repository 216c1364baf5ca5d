#include "msckf/state.h"

#include <stdexcept>

namespace lmsckf::msckf {

void ImuState::update(const Eigen::Ref<const Eigen::VectorXd>& dx) {
  q_I_G = JplQuaternion::fromSmallAngle(dx.segment<3>(kTheta)) * q_I_G;
  b_g += dx.segment<3>(kBg);
  v_G_I += dx.segment<3>(kVel);
  b_a += dx.segment<3>(kBa);
  p_G_I += dx.segment<3>(kPos);
  q_C0_I = JplQuaternion::fromSmallAngle(dx.segment<3>(kThetaExt)) * q_C0_I;
  p_I_C0 += dx.segment<3>(kPosExt);
}

void CamState::update(const Eigen::Ref<const Eigen::VectorXd>& dx) {
  q_C0_G = JplQuaternion::fromSmallAngle(dx.head<3>()) * q_C0_G;
  p_G_C0 += dx.segment<3>(3);
}

int FilterState::paramDim() const {
  int n = 0;
  for (const ParamBlock& b : params) n += b.size();
  return n;
}

int FilterState::cloneIndex(int64_t t_ns) const {
  int k = 0;
  for (const auto& kv : clones) {
    if (kv.first == t_ns) return cloneBegin() + kCloneDim * k;
    ++k;
  }
  return -1;
}

int FilterState::paramIndex(const std::string& name) const {
  int i = paramBegin();
  for (const ParamBlock& b : params) {
    if (b.name == name) return i;
    i += b.size();
  }
  return -1;
}

const ParamBlock* FilterState::param(const std::string& name) const {
  for (const ParamBlock& b : params)
    if (b.name == name) return &b;
  return nullptr;
}

void FilterState::addParam(const std::string& name, const Eigen::VectorXd& value, const Eigen::MatrixXd& P0) {
  if (paramIndex(name) >= 0) throw std::invalid_argument("FilterState::addParam: block '" + name + "' exists");
  if (P0.rows() != value.size() || P0.cols() != value.size())
    throw std::invalid_argument("FilterState::addParam: covariance of '" + name + "' is not size x size");
  const int n = dim(), at = cloneBegin(), m = static_cast<int>(value.size()), tail = n - at;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n + m, n + m);
  Q.topLeftCorner(at, at) = P.topLeftCorner(at, at);
  Q.bottomRightCorner(tail, tail) = P.bottomRightCorner(tail, tail);
  Q.topRightCorner(at, tail) = P.topRightCorner(at, tail);
  Q.bottomLeftCorner(tail, at) = P.bottomLeftCorner(tail, at);
  Q.block(at, at, m, m) = P0;
  P = std::move(Q);
  params.push_back({name, value});
}

void FilterState::applyCorrection(const Eigen::VectorXd& dx) {
  imu.update(dx.segment(imuId(), kImuDim));
  int i = paramBegin();
  for (ParamBlock& b : params) {
    b.update(dx.segment(i, b.size()));
    i += b.size();
  }
  for (auto& kv : clones) {
    kv.second.update(dx.segment(i, kCloneDim));
    i += kCloneDim;
  }
}

}  // namespace lmsckf::msckf
