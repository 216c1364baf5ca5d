#include "enhance/darkening.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace lmsckf::enhance {

DarkeningModel parseDarkening(const std::string& text, const std::string& source) {
  std::stringstream ss(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(source, "'" + item + "' is not a number (expects GAIN,READ_SIGMA[,SEED[,SHOT_DN]])");
    }
  }
  if (v.size() < 2 || v.size() > 4) throw InputError(source, "expects GAIN,READ_SIGMA[,SEED[,SHOT_DN]]");
  DarkeningModel m;
  m.gain = v[0];
  m.read_sigma = v[1];
  if (v.size() >= 3) m.seed = static_cast<unsigned>(v[2]);
  if (v.size() == 4) m.shot_dn = v[3];
  if (!(m.gain > 0 && m.gain <= 1)) throw InputError(source, "GAIN must be in (0, 1]");
  if (!(m.read_sigma >= 0) || !(m.shot_dn >= 0)) throw InputError(source, "READ_SIGMA and SHOT_DN must be >= 0");
  return m;
}

cv::Mat darkenImage(const cv::Mat& mono8, const DarkeningModel& m, unsigned rng_seed) {
  if (mono8.empty() || mono8.type() != CV_8UC1) throw InputError("darkenImage", "expected a non-empty CV_8UC1 image");
  std::mt19937 rng(rng_seed);
  std::normal_distribution<double> noise(0.0, m.read_sigma);
  std::normal_distribution<double> unit(0.0, 1.0);
  const bool shot = m.shot_dn > 0;
  cv::Mat out(mono8.size(), CV_8UC1);
  for (int y = 0; y < mono8.rows; ++y)
    for (int x = 0; x < mono8.cols; ++x) {
      const double s = m.gain * mono8.at<uint8_t>(y, x);
      double v = s;
      if (shot)
        v += std::sqrt(m.read_sigma * m.read_sigma + m.shot_dn * s) * unit(rng);
      else if (m.read_sigma > 0)
        v += noise(rng);
      out.at<uint8_t>(y, x) = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return out;
}

}  // namespace lmsckf::enhance
