#pragma once
// Order statistics of a sample, one implementation for the core and the tools.
// The conventions are stated once, here, and every function has its name:
//  - median():      even count -> mean of the two middle values (numpy, evo);
//  - upperMedian(): the element at n/2 of the sorted sample, always a sample
//                   value (even count -> the upper of the two middle values);
//  - percentile():  nearest rank: the ceil(p/100 * n)-th smallest (1-based),
//                   p = 0 gives the minimum, p = 100 the maximum; always a
//                   sample value, no interpolation.
//  - an empty sample gives std::nullopt: the caller says what it reports then
//    (`.value_or(-1.0)` for a stats column, NaN for a printout, ...).
// NaN values are not filtered: the caller removes what it does not mean to count.
#include <optional>
#include <vector>

namespace lmsckf {

/// Median, mean of the two middle values for an even count; nullopt if empty.
std::optional<double> median(std::vector<double> values);
/// Upper median: the element at index n/2 of the sorted sample; nullopt if empty.
std::optional<double> upperMedian(std::vector<double> values);
/// Nearest-rank percentile, `p` in [0, 100] (clamped); nullopt if empty.
std::optional<double> percentile(std::vector<double> values, double p);

}  // namespace lmsckf
