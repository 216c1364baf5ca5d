// lmsckf_gyro_bias: runs the gyro-bias corrector over a EuRoC-layout dataset
// and, where ground truth has biases, prints the per-axis error over time.
//
//   lmsckf_gyro_bias --dataset DIR --out bias.csv [--gt FILE] [--config YAML]
//                    [--mode paper|error_state] [--after S] [--tol R] [--every N]
//
// The CSV (one row every N samples) plots like the paper's Fig. 4:
//   t_s, b_x, b_y, b_z, sigma_x, sigma_y, sigma_z, gt_x, gt_y, gt_z, static, gravity
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "bias/bias_evaluation.h"
#include "bias/gyro_bias_corrector.h"
#include "common/error.h"
#include "dataset/euroc_dataset.h"
#include "dataset/ground_truth.h"

namespace {

void usage() {
  std::cerr << "usage: lmsckf_gyro_bias --dataset DIR --out bias.csv [--gt FILE] [--config YAML]\n"
               "                        [--mode paper|error_state] [--after S] [--tol RADPS] [--every N]\n"
               "  --gt      ground truth with biases (EuRoC CSV); default: the dataset's\n"
               "            state_groundtruth_estimate0/data.csv (or gt0/data.csv) when present\n"
               "  --config  parameter file (launch_cfg/params/gyro_bias.yaml layout)\n"
               "  --mode    overrides the config's mode\n"
               "  --after   RMSE window start, seconds after the first sample (default 3)\n"
               "  --tol     convergence tolerance, rad/s (default 2e-3)\n"
               "  --every   write one CSV row every N samples (default 10)\n";
}

std::string findMav0(const std::string& dir) {
  const std::filesystem::path p(dir);
  if (std::filesystem::is_directory(p / "mav0")) return (p / "mav0").string();
  return p.string();
}

std::string fmt(double v, const char* f = "%.5f") {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lmsckf;
  std::string dataset_dir, out_csv, gt_file, config_file, mode;
  double after_s = 3.0, tol = 2e-3;
  long every = 10;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw ConfigError("command line: " + a + " needs a value");
        return argv[++i];
      };
      if (a == "--dataset")
        dataset_dir = value();
      else if (a == "--out")
        out_csv = value();
      else if (a == "--gt")
        gt_file = value();
      else if (a == "--config")
        config_file = value();
      else if (a == "--mode")
        mode = value();
      else if (a == "--after")
        after_s = std::stod(value());
      else if (a == "--tol")
        tol = std::stod(value());
      else if (a == "--every")
        every = std::stol(value());
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else {
        throw ConfigError("command line: unknown argument '" + a + "'");
      }
    }
    if (dataset_dir.empty() || out_csv.empty()) {
      usage();
      return 2;
    }
    if (every < 1) throw ConfigError("command line: --every must be >= 1");

    bias::GyroBiasConfig cfg;
    if (!config_file.empty()) {
      ConfigNode root = ConfigNode::loadFile(config_file);
      cfg = bias::GyroBiasConfig::fromYaml(root.has("gyro_bias") ? root.child("gyro_bias") : root);
      if (root.has("gyro_bias")) root.finish();
    }
    if (!mode.empty()) {
      if (mode == "paper")
        cfg.mode = bias::FilterMode::kPaper;
      else if (mode == "error_state")
        cfg.mode = bias::FilterMode::kErrorState;
      else
        throw ConfigError("command line: --mode must be paper or error_state, got '" + mode + "'");
    }

    // A full EuRoC folder goes through EurocDataset; an IMU-only folder (no
    // cameras, e.g. the V1_02 IMU + ground-truth excerpt) is read directly.
    const std::string mav0 = findMav0(dataset_dir);
    ImuCalibration imu_calib = eurocDefaultCalibration().imu;
    std::string imu_csv = mav0 + "/imu0/data.csv";
    std::string default_gt;
    try {
      const EurocDataset ds = EurocDataset::open(dataset_dir);
      imu_calib = ds.calibration().imu;
      imu_csv = ds.imuCsv();
      if (ds.hasGroundTruth()) default_gt = ds.groundTruthCsv();
    } catch (const InputError& e) {
      if (!std::filesystem::exists(imu_csv)) throw;
      std::cerr << "note: not a full EuRoC folder (" << e.what() << "); reading " << imu_csv << " only\n";
      if (std::filesystem::exists(mav0 + "/imu0/sensor.yaml"))
        imu_calib = loadImuCalibration(mav0 + "/imu0/sensor.yaml");
    }
    for (const char* sub : {"/state_groundtruth_estimate0/data.csv", "/gt0/data.csv"}) {
      if (default_gt.empty() && std::filesystem::exists(mav0 + sub)) default_gt = mav0 + sub;
    }
    GroundTruth gt;
    bool have_gt = false;
    if (!gt_file.empty() || !default_gt.empty()) {
      gt = loadGroundTruth(gt_file.empty() ? default_gt : gt_file);
      have_gt = true;
    }
    if (have_gt && !gt.has_velocity_and_biases) {
      std::cerr << "warning: ground truth " << gt.source << " has no bias columns: no error report\n";
      have_gt = false;
    }

    bias::GyroBiasCorrector corrector(cfg, imu_calib);
    std::ofstream out(out_csv);
    if (!out) throw InputError(out_csv, "cannot open for writing");
    out << "t_s,b_x,b_y,b_z,sigma_x,sigma_y,sigma_z,gt_x,gt_y,gt_z,static,gravity\n";

    ImuCsvReader reader(imu_csv);
    ImuSample s;
    std::vector<bias::BiasTrackPoint> track;
    long n = 0;
    int64_t t0 = 0;
    uint64_t warned = 0;
    while (reader.next(s)) {
      const bias::SampleResult r = corrector.addImu(s);
      if (r == bias::SampleResult::kDroppedNonFinite || r == bias::SampleResult::kDroppedOutOfOrder ||
          r == bias::SampleResult::kGap) {
        if (warned++ < 20) std::cerr << "warning: " << corrector.lastWarning() << "\n";
      }
      if (n == 0) t0 = s.t_ns;
      const GyroBiasEstimate& e = corrector.estimate();
      const Eigen::Vector3d sig = e.covariance_radps2.diagonal().cwiseMax(0.0).cwiseSqrt();
      track.push_back({s.t_ns, e.bias_radps, sig});
      if (n % every == 0) {
        Eigen::Vector3d g = Eigen::Vector3d::Constant(NAN);
        if (have_gt) bias::groundTruthBiasAt(gt, s.t_ns, &g);
        char buf[512];
        std::snprintf(buf, sizeof buf, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%s,%s,%d,%d\n", toSeconds(s.t_ns - t0),
                      e.bias_radps.x(), e.bias_radps.y(), e.bias_radps.z(), sig.x(), sig.y(), sig.z(),
                      fmt(g.x(), "%.6f").c_str(), fmt(g.y(), "%.6f").c_str(), fmt(g.z(), "%.6f").c_str(),
                      corrector.lastWasStatic() ? 1 : 0, corrector.lastWasGravityUpdate() ? 1 : 0);
        out << buf;
      }
      ++n;
    }

    const auto& c = corrector.counters();
    const auto obs = corrector.observability();
    const GyroBiasEstimate& e = corrector.estimate();
    std::printf("dataset      %s (%ld IMU samples, %.1f s)\n", mav0.c_str(), n,
                track.empty() ? 0.0 : toSeconds(track.back().t_ns - t0));
    std::printf("mode         %s\n", bias::toString(cfg.mode).c_str());
    std::printf("final bias   (%.5f, %.5f, %.5f) rad/s  sigma (%.5f, %.5f, %.5f)  valid %s\n", e.bias_radps.x(),
                e.bias_radps.y(), e.bias_radps.z(), obs.sigma_radps.x(), obs.sigma_radps.y(), obs.sigma_radps.z(),
                e.valid ? "yes" : "no");
    std::printf("axis status  x %s, y %s, z %s; sigma along gravity %.5f, max normal to it %.5f rad/s\n",
                bias::toString(obs.axis[0]).c_str(), bias::toString(obs.axis[1]).c_str(),
                bias::toString(obs.axis[2]).c_str(), obs.sigma_along_gravity_radps, obs.sigma_max_horizontal_radps);
    std::printf("gate         duty cycle %.3f (%llu gravity updates; rejected: norm %llu, rate %llu, jerk %llu)\n",
                c.gateDutyCycle(), (unsigned long long)c.gravity_updates, (unsigned long long)c.gate_rejected_norm,
                (unsigned long long)c.gate_rejected_rate, (unsigned long long)c.gate_rejected_jerk);
    std::printf("static       duty cycle %.3f (%llu zero-rate updates)\n", c.staticDutyCycle(),
                (unsigned long long)c.static_updates);
    std::printf("input        %llu in, %llu gaps, %llu out-of-order dropped, %llu non-finite dropped\n",
                (unsigned long long)c.samples_in, (unsigned long long)c.gaps,
                (unsigned long long)c.dropped_out_of_order, (unsigned long long)c.dropped_non_finite);
    if (have_gt) {
      const bias::BiasEvaluation ev = bias::evaluateBiasTrack(track, gt, after_s, tol);
      std::printf("ground truth %s (%zu samples compared)\n", gt.source.c_str(), ev.compared);
      std::printf("error [rad/s]          x          y          z\n");
      auto row = [](const char* name, const Eigen::Vector3d& v, const char* f) {
        std::printf("%-18s %10s %10s %10s\n", name, fmt(v.x(), f).c_str(), fmt(v.y(), f).c_str(),
                    fmt(v.z(), f).c_str());
      };
      char label[64];
      std::snprintf(label, sizeof label, "converge<%.0e [s]", tol);
      row(label, ev.converge_time_s, "%.2f");
      row("RMSE after conv", ev.rmse_after_converge, "%.5f");
      std::snprintf(label, sizeof label, "RMSE t>=%.0fs", after_s);
      row(label, ev.rmse_after_t, "%.5f");
      std::snprintf(label, sizeof label, "max|e| t>=%.0fs", after_s);
      row(label, ev.max_abs_after_t, "%.5f");
      row("final", ev.final_error, "%.5f");
    }
    std::printf("wrote        %s\n", out_csv.c_str());
    return 0;
  } catch (const std::exception& ex) {
    std::cerr << "lmsckf_gyro_bias: " << ex.what() << "\n";
    return 1;
  }
}
