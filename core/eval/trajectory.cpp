#include "eval/trajectory.h"

#include <filesystem>

#include "common/error.h"

namespace lmsckf::eval {

Trajectory fromGroundTruth(const GroundTruth& gt) {
  Trajectory out;
  out.reserve(gt.samples.size());
  for (const GroundTruthSample& s : gt.samples) out.push_back({s.t_ns, s.p_W_B, s.q_W_B_hamilton.normalized()});
  return out;
}

Trajectory loadTrajectory(const std::string& file_or_dir) {
  namespace fs = std::filesystem;
  std::string file = file_or_dir;
  if (fs::is_directory(file_or_dir)) {
    const fs::path dir(file_or_dir);
    const fs::path candidates[] = {dir / "mav0" / "state_groundtruth_estimate0" / "data.csv",
                                   dir / "state_groundtruth_estimate0" / "data.csv"};
    file.clear();
    for (const fs::path& c : candidates) {
      if (fs::is_regular_file(c)) {
        file = c.string();
        break;
      }
    }
    if (file.empty()) {
      throw InputError(file_or_dir,
                       "is a folder without mav0/state_groundtruth_estimate0/data.csv or "
                       "state_groundtruth_estimate0/data.csv");
    }
  } else if (!fs::exists(file_or_dir)) {
    throw InputError(file_or_dir, "no such file or folder");
  }
  Trajectory t = fromGroundTruth(loadGroundTruth(file));
  if (t.empty()) throw InputError(file, "contains no poses");
  checkTrajectory(t, file);
  return t;
}

void checkTrajectory(const Trajectory& trajectory, const std::string& source) {
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& p = trajectory[i];
    if (!p.p_W_B.allFinite() || !p.q_W_B_hamilton.coeffs().allFinite()) {
      throw InputError(source, "pose " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && p.t_ns <= trajectory[i - 1].t_ns) {
      throw InputError(source, "timestamps must strictly increase (pose " + std::to_string(i) + ")");
    }
  }
}

}  // namespace lmsckf::eval
