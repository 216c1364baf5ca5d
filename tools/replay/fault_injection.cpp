#include "fault_injection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/types.h"

namespace lmsckf::replay {

namespace {

std::vector<std::string> splitOn(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  return out;
}

double number(const std::string& item, const std::string& v) {
  try {
    size_t pos = 0;
    const double x = std::stod(v, &pos);
    if (pos != v.size() || !std::isfinite(x) || x < 0.0) throw std::invalid_argument(v);
    return x;
  } catch (const std::exception&) {
    throw InputError("--inject", "'" + item + "': expected a number >= 0, got '" + v + "'");
  }
}

}  // namespace

FaultInjector::FaultInjector(const std::string& spec, uint64_t seed) : rng_(seed) {
  // kind -> number of ':'-separated values it takes
  const std::map<std::string, size_t> arity = {{"drop-images", 1},   {"imu-gap", 2},     {"imu-duplicate", 2},
                                               {"imu-reorder", 2},   {"imu-nan", 1},     {"imu-inf", 1},
                                               {"corrupt-image", 1}, {"noise-image", 1}, {"wrong-encoding", 1},
                                               {"wrong-step", 1},    {"burst", 3}};
  for (const std::string& item : splitOn(spec, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    const std::string kind = item.substr(0, eq);
    const auto it = arity.find(kind);
    if (it == arity.end() || eq == std::string::npos)
      throw InputError("--inject", "unknown fault '" + item +
                                       "' (drop-images=P, imu-gap=T:D, imu-duplicate=T:N, imu-reorder=T:N, "
                                       "imu-nan=T, imu-inf=T, corrupt-image=T, noise-image=T, wrong-encoding=T, "
                                       "wrong-step=T, burst=T:D:K)");
    const std::vector<std::string> v = splitOn(item.substr(eq + 1), ':');
    if (v.size() != it->second)
      throw InputError("--inject", "'" + item + "' takes " + std::to_string(it->second) + " value(s)");
    Item f;
    f.kind = kind;
    if (kind == "drop-images") {
      f.k = number(item, v[0]);
      if (f.k > 1.0) throw InputError("--inject", "'" + item + "': a probability in [0, 1]");
    } else {
      f.t_s = number(item, v[0]);
      if (kind == "imu-gap" || kind == "burst") f.d_s = number(item, v[1]);
      if (kind == "imu-duplicate" || kind == "imu-reorder") f.n = static_cast<int>(number(item, v[1]));
      if (kind == "burst") {
        f.k = number(item, v[2]);
        if (!(f.k >= 1.0)) throw InputError("--inject", "'" + item + "': the burst factor K must be >= 1");
      }
    }
    items_.push_back(f);
  }
}

double FaultInjector::rel(int64_t t_ns) const {
  return toSeconds(t_ns - origin_ns_);
}

double FaultInjector::burstAheadS(int64_t t_ns) const {
  const double t = rel(t_ns);
  double ahead = 0.0;
  for (const Item& f : items_)
    if (f.kind == "burst") ahead += std::clamp(t - f.t_s, 0.0, f.d_s) * (1.0 - 1.0 / f.k);
  return ahead;
}

std::vector<sensor_msgs::msg::Imu> FaultInjector::imu(const sensor_msgs::msg::Imu& msg_in, int64_t t_ns) {
  const double t = rel(t_ns);
  sensor_msgs::msg::Imu msg = msg_in;
  int copies = 1;
  bool swap = false;
  for (Item& f : items_) {
    if (f.kind == "imu-gap" && t >= f.t_s && t < f.t_s + f.d_s) {
      ++counts_["imu_gap_samples"];
      return {};
    }
    if (t < f.t_s || f.done) continue;
    if (f.kind == "imu-nan" || f.kind == "imu-inf") {
      if (f.kind == "imu-nan")
        msg.angular_velocity().x(std::numeric_limits<double>::quiet_NaN());
      else
        msg.linear_acceleration().z(std::numeric_limits<double>::infinity());
      ++counts_[f.kind == "imu-nan" ? "imu_nan" : "imu_inf"];
      f.done = true;
    } else if (f.kind == "imu-duplicate") {
      copies = 2;
      ++counts_["imu_duplicates"];
      f.done = --f.n <= 0;
    } else if (f.kind == "imu-reorder" && !held_) {
      swap = true;
      ++counts_["imu_swaps"];
      f.done = --f.n <= 0;
    }
  }
  if (held_) {  // second of a swapped pair: it goes first
    std::vector<sensor_msgs::msg::Imu> out = {msg, *held_};
    held_.reset();
    return out;
  }
  if (swap) {
    held_ = msg;
    return {};
  }
  return std::vector<sensor_msgs::msg::Imu>(static_cast<size_t>(copies), msg);
}

bool FaultInjector::image(sensor_msgs::msg::Image& msg, int64_t t_ns, bool cam0) {
  const double t = rel(t_ns);
  for (Item& f : items_) {
    if (f.kind == "drop-images") {
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < f.k) {
        ++counts_["dropped_images"];
        return false;
      }
      continue;
    }
    if (!cam0 || f.done || t < f.t_s || msg.data().empty()) continue;
    if (f.kind == "corrupt-image") {
      msg.data().resize(msg.data().size() / 2);
    } else if (f.kind == "noise-image") {
      std::uniform_int_distribution<int> px(0, 255);
      for (auto& b : msg.data()) b = static_cast<uint8_t>(px(rng_));
    } else if (f.kind == "wrong-encoding") {
      msg.encoding("rgb8");
    } else if (f.kind == "wrong-step") {
      msg.step(msg.width() - 1);
    } else {
      continue;
    }
    std::string key = f.kind;
    std::replace(key.begin(), key.end(), '-', '_');
    ++counts_[key];
    f.done = true;
  }
  return true;
}

std::string FaultInjector::summary() const {
  std::string out;
  for (const auto& [k, n] : counts_) out += (out.empty() ? "" : ", ") + k + " " + std::to_string(n);
  return out;
}

}  // namespace lmsckf::replay
