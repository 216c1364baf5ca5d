// lmsckf_run: the whole L-MSCKF (enhancer, tracker, gyro-bias corrector,
// MSCKF backend) over a EuRoC-layout dataset in one process, in timestamp
// order, deterministic. Writes the camera-rate trajectory (pose of the body
// in the world) in TUM format, seconds. Bad input items are dropped, counted
// and named (pipeline/input_guard.h; --strict: the first one stops the run);
// whatever was computed is written also when the run stops early (a bad
// input with --strict, an error, SIGINT/SIGTERM).
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "dataset/euroc_dataset.h"
#include "dataset/sequence_source.h"
#include "eval/evaluate.h"
#include "pipeline/pipeline.h"
#include "pipeline/sequence_run.h"

namespace {

using namespace lmsckf;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void onSignal(int sig) {
  g_signal = sig;
}

void usage(std::ostream& os) {
  os << "usage: lmsckf_run --dataset DIR [--config FILE] --out traj.tum [--no-enhance] [--no-bias-correction]\n"
        "                  [--start-s S] [--duration-s S] [--timing-csv FILE] [--strict] [--quiet]\n"
        "  --dataset DIR         EuRoC ASL folder (DIR/mav0/... or the mav0 folder)\n"
        "  --config FILE         combined parameter file (launch_cfg/params/pipeline.yaml); default: built-in "
        "defaults\n"
        "  --out FILE            trajectory, TUM 't[s] x y z qx qy qz qw' (body in world), camera rate\n"
        "  --no-enhance          raw images to the tracker\n"
        "  --no-bias-correction  no gyro-bias corrector (tracker and backend get no bias estimate)\n"
        "  --start-s, --duration-s  excerpt, seconds after the first stereo frame\n"
        "  --timing-csv FILE     per-frame CPU ms of each stage\n"
        "  --strict              stop at the first bad input (default: drop it, count it, name it, go on)\n"
        "  --quiet               no progress bar\n"
        "The trajectory and timing are written also when the run stops early (bad input with --strict,\n"
        "an error, SIGINT/SIGTERM). Exit status: 0 complete, 1 error, 3 stopped at a bad input (--strict),\n"
        "128+N on signal N. OpenCV runs single-threaded (one core), as the timing targets assume.\n";
}

std::string arg(int argc, char** argv, int& i) {
  if (i + 1 >= argc) throw InputError(argv[i], "needs a value");
  return argv[++i];
}

double parseSeconds(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double s = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(s >= 0.0))
    throw InputError(flag, "must be a number of seconds >= 0, got '" + v + "'");
  return s;
}

void progressBar(size_t done, size_t total, double t_s, double cpu_ms, bool initialized) {
  const int width = 30;
  const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int fill = static_cast<int>(f * width + 0.5);
  std::fprintf(stderr, "\r[%s%s] %zu/%zu frames  t=%6.1fs  %.2f ms/frame  %s", std::string(fill, '#').c_str(),
               std::string(width - fill, '.').c_str(), done, total, t_s,
               done ? cpu_ms / static_cast<double>(done) : 0.0, initialized ? "tracking    " : "initializing");
  std::fflush(stderr);
}

int run(int argc, char** argv) {
  std::string dataset_dir, config_file, out_file, timing_csv;
  bool no_enhance = false, no_bias = false, quiet = false, strict = false;
  double start_s = 0.0, duration_s = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else if (a == "--dataset") {
      dataset_dir = arg(argc, argv, i);
    } else if (a == "--config") {
      config_file = arg(argc, argv, i);
    } else if (a == "--out") {
      out_file = arg(argc, argv, i);
    } else if (a == "--no-enhance") {
      no_enhance = true;
    } else if (a == "--no-bias-correction") {
      no_bias = true;
    } else if (a == "--start-s") {
      start_s = parseSeconds(a, arg(argc, argv, i));
    } else if (a == "--duration-s") {
      duration_s = parseSeconds(a, arg(argc, argv, i));
    } else if (a == "--timing-csv") {
      timing_csv = arg(argc, argv, i);
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--strict") {
      strict = true;
    } else {
      std::cerr << "lmsckf_run: unknown argument '" << a << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (dataset_dir.empty() || out_file.empty()) {
    std::cerr << "lmsckf_run: --dataset and --out are required\n";
    usage(std::cerr);
    return 2;
  }
  cv::setNumThreads(0);  // sequential OpenCV: everything on this thread, one core
  // From here on a signal ends the run at the next event, with its outputs written.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  pipeline::PipelineConfig cfg;
  if (!config_file.empty()) cfg = pipeline::PipelineConfig::fromYamlFile(config_file);
  if (no_enhance) cfg.enhance = false;
  if (no_bias) cfg.bias_correction = false;

  const EurocFolderSource source(dataset_dir);
  const EurocDataset& ds = source.dataset();
  for (const std::string& w : ds.warnings()) std::cerr << "lmsckf_run: warning: " << w << "\n";
  if (ds.cam0().empty()) throw InputError(dataset_dir, "has no cam0 images");
  SequencePlayer::Options popt;
  const int64_t t_first = ds.cam0().front().t_ns;
  popt.start_ns = t_first + toNanoseconds(start_s);
  if (duration_s >= 0.0) popt.end_ns = popt.start_ns + toNanoseconds(duration_s);
  const std::unique_ptr<SequencePlayer> player = source.play(popt);
  {  // fail early on an unwritable output
    std::ofstream probe(out_file);
    if (!probe) throw InputError(out_file, "cannot write");
  }

  pipeline::Pipeline pipe(ds.calibration(), cfg);
  std::cerr << "lmsckf_run: " << dataset_dir << ": enhance " << (cfg.enhance ? "on" : "off") << ", bias correction "
            << (cfg.bias_correction ? "on" : "off") << ", gyro-bias fusion "
            << msckf::toString(cfg.msckf.gyro_bias_fusion) << (strict ? ", strict input" : "") << "\n";

  pipeline::SequenceRunOptions ro;
  ro.strict = strict;
  ro.imu_source = ds.imuCsv();
  ro.width = ds.calibration().cam0.model.width();
  ro.height = ds.calibration().cam0.model.height();
  ro.log = [&](const std::string& line) {
    if (!quiet) std::fputc('\n', stderr);  // off the progress bar's line
    std::cerr << "lmsckf_run: " << line << "\n";
  };
  ro.stop_requested = [] { return g_signal != 0; };
  double pipeline_cpu_ms = 0.0;
  size_t frames_seen = 0;
  ro.on_frame = [&](const pipeline::FrameResult& r) {
    ++frames_seen;
    pipeline_cpu_ms += pipe.trackTimer().cpuPerFrameMs().back() + pipe.enhanceTimer().cpuPerFrameMs().back() +
                       pipe.biasTimer().cpuPerFrameMs().back() + pipe.backendTimer().cpuPerFrameMs().back();
    if (!quiet && (frames_seen % 10 == 0 || frames_seen == player->framesTotal())) {
      progressBar(player->framesDone(), player->framesTotal(), toSeconds(r.t_ns - t_first), pipeline_cpu_ms,
                  pipe.backendStatus().initialized);
    }
  };
  const pipeline::SequenceRunResult res = pipeline::runSequence(*player, pipe, ro);
  if (!quiet) std::fputc('\n', stderr);
  // Written whatever ended the run: what was computed is never lost.
  const std::vector<GroundTruthSample>& traj = res.trajectory;
  writeTum(out_file, traj);
  const size_t frames = res.frames;
  const int64_t first_frame_ns = res.first_frame_ns, last_frame_ns = res.last_frame_ns;
  const int64_t first_pose_ns = res.first_pose_ns;
  if (!timing_csv.empty()) {
    std::ofstream c(timing_csv);
    if (!c) throw InputError(timing_csv, "cannot write");
    c << "frame,decode_ms,enhance_ms,gyro_bias_ms,track_ms,backend_ms\n";
    for (size_t k = 0; k < frames; ++k) {
      c << k << "," << res.decode_cpu_ms[k] << "," << pipe.enhanceTimer().cpuPerFrameMs()[k] << ","
        << pipe.biasTimer().cpuPerFrameMs()[k] << "," << pipe.trackTimer().cpuPerFrameMs()[k] << ","
        << pipe.backendTimer().cpuPerFrameMs()[k] << "\n";
    }
  }

  // ---- summary ----
  const double span_s =
      toSeconds(last_frame_ns - first_frame_ns) +
      (frames > 1 ? toSeconds(last_frame_ns - first_frame_ns) / static_cast<double>(frames - 1) : 0.0);
  const std::vector<pipeline::TimingSummary> timing = pipe.timing();
  const pipeline::TimingSummary decode =
      pipeline::summarize("png decode (excluded)", res.decode_cpu_ms, res.decode_wall_ms);
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  os << "\n| stage | CPU mean ms | CPU p99 ms | CPU max ms | wall mean ms | wall p99 ms "
        "|\n|---|---:|---:|---:|---:|---:|\n";
  for (const pipeline::TimingSummary& t : timing) {
    os << "| " << t.stage << " | " << t.cpu_mean_ms << " | " << t.cpu_p99_ms << " | " << t.cpu_max_ms << " | "
       << t.wall_mean_ms << " | " << t.wall_p99_ms << " |\n";
  }
  os << "| " << decode.stage << " | " << decode.cpu_mean_ms << " | " << decode.cpu_p99_ms << " | " << decode.cpu_max_ms
     << " | " << decode.wall_mean_ms << " | " << decode.wall_p99_ms << " |\n\n";
  const pipeline::TimingSummary& total = timing.back();
  os << "frames " << frames << " (" << span_s << " s of data), enhanced " << res.enhanced_frames << ", with pose "
     << res.frames_with_pose << "\n";
  os << "dropped inputs: " << res.dropped_summary << "\n";
  if (total.cpu_total_ms > 0.0) {
    os << "real-time factor (pipeline, PNG decoding excluded): CPU " << span_s / (total.cpu_total_ms * 1e-3)
       << "x, wall " << span_s / (total.wall_total_ms * 1e-3) << "x\n";
  }
  const msckf::EstimatorStatus st = pipe.backendStatus();
  os << "backend: " << (st.initialized ? "initialized" : "NOT initialized");
  if (first_pose_ns >= 0)
    os << ", first pose " << toSeconds(first_pose_ns - first_frame_ns) << " s after the first frame";
  os << ", divergences " << st.divergences << ", resets " << st.resets << ", rejected inputs " << st.rejected_inputs;
  if (!st.last_divergence.empty()) os << " (last: " << st.last_divergence << ")";
  if (st.time_offset_sigma_s > 0.0) {
    char td[96];
    std::snprintf(td, sizeof(td), ", time offset t_d %.3f ms (sigma %.3f ms)", 1e3 * st.time_offset_s,
                  1e3 * st.time_offset_sigma_s);
    os << td;
  }
  if (!st.message.empty()) os << ", status: " << st.message;
  os << "\n";
  os << "trajectory: " << out_file << " (" << traj.size() << " poses)\n";
  if (ds.hasGroundTruth() && traj.size() >= 10) {
    try {
      const eval::Trajectory gt = eval::fromGroundTruth(ds.loadGroundTruth());
      eval::Trajectory est;
      for (const GroundTruthSample& s : traj) est.push_back({s.t_ns, s.p_W_B, s.q_W_B_hamilton});
      const eval::SequenceEvaluation e = eval::evaluateSequence("run", est, gt);
      os << std::setprecision(3) << "ATE (posyaw): RMSE " << e.ate.translation_m.rmse << " m, max "
         << e.ate.translation_m.max << " m, rotation RMSE " << e.ate.rotation_rad.rmse << " rad, coverage "
         << 100.0 * e.coverage.fraction << " % (after first pose " << 100.0 * e.coverage.fraction_after_first
         << " %)\n";
    } catch (const std::exception& ex) {
      os << "ATE: not computed (" << ex.what() << ")\n";
    }
  }
  os << "run: " << pipeline::toString(res.end);
  if (res.end == pipeline::SequenceRunResult::End::kInterrupted) os << " by signal " << g_signal;
  if (!res.message.empty()) os << ": " << res.message;
  os << "\n";
  std::cerr << os.str();
  switch (res.end) {
    case pipeline::SequenceRunResult::End::kComplete:
      return 0;
    case pipeline::SequenceRunResult::End::kBadInput:
      return 3;
    case pipeline::SequenceRunResult::End::kInterrupted:
      return 128 + static_cast<int>(g_signal);
    case pipeline::SequenceRunResult::End::kError:
      break;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "\nlmsckf_run: error: " << e.what() << "\n";
    return 1;
  }
}
