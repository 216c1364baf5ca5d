#pragma once
// Summary statistics of an error sequence, as evo reports them (numpy:
// std is the population standard deviation; the median is lmsckf::median,
// common/statistics.h: the mean of the two middle values for an even count).
#include <cstddef>
#include <vector>

namespace lmsckf::eval {

/// Statistics of one error sequence, in the unit of its values.
struct ErrorStats {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;  ///< population standard deviation
  double min = 0.0;
  double max = 0.0;
};

/// All zeros (count 0) for an empty input.
ErrorStats computeStats(std::vector<double> values);

}  // namespace lmsckf::eval
