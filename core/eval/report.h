#pragma once
// Markdown / CSV tables of evaluation results.
#include <ostream>
#include <vector>

#include "eval/evaluate.h"

namespace lmsckf::eval {

/// ATE table: one row per sequence (+ a mean row when there are several):
/// pairs, coverage, translation RMSE/mean/median/std/max [m], rotation
/// RMSE/mean/median/std [rad].
void writeAteMarkdown(std::ostream& os, const std::vector<SequenceEvaluation>& results, AlignmentMode mode);
/// RPE table: per sequence and distance, translation mean/RMSE [m], % of d, rotation mean [rad].
void writeRpeMarkdown(std::ostream& os, const std::vector<SequenceEvaluation>& results);
/// One machine-readable row per sequence (header first).
void writeCsv(std::ostream& os, const std::vector<SequenceEvaluation>& results, AlignmentMode mode);

}  // namespace lmsckf::eval
