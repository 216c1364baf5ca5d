// lmsckf_eval: scores estimated trajectories against ground truth.
//
//   lmsckf_eval --est traj.tum --gt DIR_or_file [--name N] [--est ... --gt ...]...
//               [--list FILE] [--align se3|posyaw|sim3|none] [--assoc interpolate|nearest]
//               [--max-dt-ms 20] [--rpe 1,2,5] [--min-poses 10] [--csv FILE] [--aligned-out PREFIX]
//
// --list FILE: one sequence per line, "name est_file gt_file_or_dir" (# comments).
// Prints an ATE table and an RPE table in markdown on stdout.
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/types.h"
#include "eval/evaluate.h"
#include "eval/report.h"

namespace {

using namespace lmsckf;
using namespace lmsckf::eval;

struct Job {
  std::string name, est, gt;
};

void usage(std::ostream& os) {
  os << "usage: lmsckf_eval --est EST.tum --gt GT [--name NAME] [--est ... --gt ... ]...\n"
        "                   [--list FILE] [--align se3|posyaw|sim3|none] [--assoc interpolate|nearest]\n"
        "                   [--max-dt-ms MS] [--rpe D1,D2,...] [--min-poses N] [--csv FILE]\n"
        "                   [--aligned-out PREFIX]\n"
        "  EST   TUM file (t[s] tx ty tz qx qy qz qw), pose of body in world\n"
        "  GT    TUM file, EuRoC state_groundtruth_estimate0/data.csv, or a EuRoC dataset folder\n"
        "  --list FILE        lines 'name est gt' (several sequences at once)\n"
        "  --align            default posyaw (4-DoF, the VIO gauge)\n"
        "  --assoc            default interpolate (GT interpolated at the estimate stamp)\n"
        "  --max-dt-ms        association tolerance, default 20\n"
        "  --rpe              RPE path lengths in m, default 1,2,5\n"
        "  --min-poses        fewer associated poses is an error, default 10\n"
        "  --csv FILE         also write one CSV row per sequence\n"
        "  --aligned-out P    write P<name>_est_aligned.txt / P<name>_gt.txt (t x y z, for plots)\n";
}

std::string baseName(const std::string& path) {
  std::string s = path;
  while (!s.empty() && s.back() == '/') s.pop_back();
  const size_t slash = s.find_last_of('/');
  if (slash != std::string::npos) s = s.substr(slash + 1);
  const size_t dot = s.find_last_of('.');
  if (dot != std::string::npos && dot > 0) s = s.substr(0, dot);
  return s;
}

std::vector<Job> readList(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open list file");
  std::vector<Job> jobs;
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream ls(line);
    Job j;
    if (!(ls >> j.name)) continue;  // blank
    std::string extra;
    if (!(ls >> j.est >> j.gt) || (ls >> extra)) throw InputError(file, n, "expected 'name est gt'");
    jobs.push_back(j);
  }
  if (jobs.empty()) throw InputError(file, "lists no sequence");
  return jobs;
}

std::vector<double> parseDistances(const std::string& s) {
  std::vector<double> d;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v > 0.0)) throw InputError("--rpe", "bad distance '" + item + "'");
    d.push_back(v);
  }
  return d;
}

void writeAligned(const std::string& prefix, const SequenceEvaluation& r) {
  const std::string est_file = prefix + r.name + "_est_aligned.txt";
  const std::string gt_file = prefix + r.name + "_gt.txt";
  std::ofstream e(est_file), g(gt_file);
  if (!e || !g) throw InputError(est_file, "cannot write");
  e << std::fixed << std::setprecision(6);
  g << std::fixed << std::setprecision(6);
  e << "# t[s] x y z (estimate aligned to ground truth)\n";
  g << "# t[s] x y z (ground truth at the estimate stamps)\n";
  for (const PosePair& p : r.aligned_pairs) {
    e << toSeconds(p.t_ns) << " " << p.est.p_W_B.x() << " " << p.est.p_W_B.y() << " " << p.est.p_W_B.z() << "\n";
    g << toSeconds(p.t_ns) << " " << p.gt.p_W_B.x() << " " << p.gt.p_W_B.y() << " " << p.gt.p_W_B.z() << "\n";
  }
}

int run(int argc, char** argv) {
  std::vector<Job> jobs;
  EvaluationOptions opt;
  std::string csv_file, aligned_prefix;
  std::string pending_name;
  auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc) throw InputError(argv[i], "needs a value");
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else if (a == "--est") {
      jobs.push_back({pending_name, value(i), ""});
      pending_name.clear();
    } else if (a == "--gt") {
      if (jobs.empty() || !jobs.back().gt.empty()) throw InputError("--gt", "must follow its --est");
      jobs.back().gt = value(i);
    } else if (a == "--name") {
      // Names the --est that precedes it (or the next one if none is open).
      const std::string n = value(i);
      if (!jobs.empty() && jobs.back().name.empty()) {
        jobs.back().name = n;
      } else {
        pending_name = n;
      }
    } else if (a == "--list") {
      const std::vector<Job> l = readList(value(i));
      jobs.insert(jobs.end(), l.begin(), l.end());
    } else if (a == "--align") {
      opt.alignment = parseAlignmentMode(value(i));
    } else if (a == "--assoc") {
      opt.association.mode = parseAssociationMode(value(i));
    } else if (a == "--max-dt-ms") {
      const double ms = std::atof(value(i).c_str());
      if (!(ms > 0.0 && ms <= 1000.0)) throw InputError("--max-dt-ms", "must be in (0, 1000]");
      opt.association.max_dt_ns = static_cast<int64_t>(ms * 1e6);
    } else if (a == "--rpe") {
      opt.rpe.distances_m = parseDistances(value(i));
    } else if (a == "--min-poses") {
      const int n = std::atoi(value(i).c_str());
      if (n < 3) throw InputError("--min-poses", "must be >= 3");
      opt.min_pairs = static_cast<size_t>(n);
    } else if (a == "--csv") {
      csv_file = value(i);
    } else if (a == "--aligned-out") {
      aligned_prefix = value(i);
    } else {
      std::cerr << "lmsckf_eval: unknown argument '" << a << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (jobs.empty()) {
    std::cerr << "lmsckf_eval: no sequence given (--est/--gt or --list)\n";
    usage(std::cerr);
    return 2;
  }
  std::vector<SequenceEvaluation> results;
  for (Job& j : jobs) {
    if (j.gt.empty()) throw InputError(j.est, "has no matching --gt");
    if (j.name.empty()) j.name = baseName(j.est);
    const Trajectory est = loadTrajectory(j.est);
    const Trajectory gt = loadTrajectory(j.gt);
    results.push_back(evaluateSequence(j.name, est, gt, opt));
    const SequenceEvaluation& r = results.back();
    if (r.pairs < r.est_poses) {
      std::cerr << "lmsckf_eval: " << j.name << ": " << (r.est_poses - r.pairs) << " of " << r.est_poses
                << " estimates have no ground truth within tolerance (ignored)\n";
    }
    if (opt.alignment != AlignmentMode::kNone && r.gt_position_spread_m < 0.2) {
      std::cerr << "lmsckf_eval: " << j.name << ": warning: ground truth spreads only " << r.gt_position_spread_m
                << " m (RMS): the " << toString(opt.alignment)
                << " alignment is ill-determined, rotation errors are not meaningful (use --align none and the "
                   "drift column for static sequences)\n";
    }
    if (!aligned_prefix.empty()) writeAligned(aligned_prefix, r);
  }
  writeAteMarkdown(std::cout, results, opt.alignment);
  std::cout << "\n";
  writeRpeMarkdown(std::cout, results);
  if (!csv_file.empty()) {
    std::ofstream c(csv_file);
    if (!c) throw InputError(csv_file, "cannot write");
    writeCsv(c, results, opt.alignment);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "lmsckf_eval: error: " << e.what() << "\n";
    return 1;
  }
}
