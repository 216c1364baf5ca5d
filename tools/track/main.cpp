// lmsckf_track: runs the stereo feature tracker over a EuRoC-layout dataset
// (optionally after the enhancer), writes per-frame statistics and can draw
// the tracks for a person to look at.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/error.h"
#include "common/statistics.h"
#include "dataset/euroc_dataset.h"
#include "track/stereo_tracker.h"
#include "track_drawing.h"
#ifdef LMSCKF_TRACK_WITH_SYNTH
#include "synth/truth_checker.h"
#endif
#ifdef LMSCKF_TRACK_WITH_ENHANCER
#include "enhance/enhance_config.h"
#include "enhance/stereo_enhancer.h"
#endif

namespace {

void usage() {
  std::cerr << "usage: lmsckf_track --dataset DIR [--config tracker.yaml] [--enhance CONFIG] --out stats.csv\n"
               "                    [--video out.mp4|--frames DIR] [--frames-every N] [--max-frames N]\n"
               "  --dataset DIR      EuRoC-layout folder (DIR or DIR/mav0)\n"
               "  --config FILE      tracker parameters (launch_cfg/params/tracker.yaml); defaults otherwise\n"
               "  --enhance FILE     run the stereo enhancer with this config before tracking\n"
               "  --out FILE         per-frame statistics (CSV)\n"
               "  --video FILE       write a video with the tracks drawn (MPEG-4 part 2 in .mp4/.avi, 20 fps)\n"
               "  --frames DIR       write PNGs with the tracks drawn (every --frames-every frame, default 1)\n"
               "  --max-frames N     stop after N stereo frames\n"
               "  --no-imu           ignore the IMU (tracking without the gyro prior)\n"
               "  --gyro-bias X,Y,Z  constant gyro bias (rad/s, IMU frame) subtracted in the rotation prior\n"
               "                     (default 0: the raw gyro; in L-MSCKF the bias corrector supplies it)\n"
               "  --synth-truth FILE the SynthConfig YAML that made a lmsckf_synth DATASET: check every track\n"
               "                     against the true geometry (reprojection > --truth-px, default 2)\n"
               "  --truth-out FILE   per-frame truth statistics (CSV)\n"
               "  --truth-obs FILE   every checked observation with its reprojection errors (CSV)\n";
}

// Upper median of the valid entries (the stats use -1 for "none").
double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return x < 0.0; }), v.end());
  return lmsckf::upperMedian(std::move(v)).value_or(-1.0);
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, config_file, enhance_file, out_file, frames_dir, video_file, truth_file, truth_out, truth_obs;
  double truth_px = 2.0;
  long max_frames = -1, frames_every = 1;
  bool use_imu = true;
  std::optional<Eigen::Vector3d> gyro_bias_radps;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "lmsckf_track: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--dataset")
      dataset = value();
    else if (a == "--config")
      config_file = value();
    else if (a == "--enhance")
      enhance_file = value();
    else if (a == "--out")
      out_file = value();
    else if (a == "--frames")
      frames_dir = value();
    else if (a == "--frames-every")
      frames_every = std::max(1L, std::stol(value()));
    else if (a == "--max-frames")
      max_frames = std::stol(value());
    else if (a == "--no-imu")
      use_imu = false;
    else if (a == "--gyro-bias") {
      const std::string v = value();
      Eigen::Vector3d b;
      char c1 = 0, c2 = 0;
      std::istringstream is(v);
      if (!(is >> b.x() >> c1 >> b.y() >> c2 >> b.z()) || c1 != ',' || c2 != ',' || !is.eof() || !b.allFinite()) {
        std::cerr << "lmsckf_track: --gyro-bias '" << v << "': expected three finite numbers X,Y,Z in rad/s\n";
        return 2;
      }
      gyro_bias_radps = b;
    } else if (a == "--synth-truth")
      truth_file = value();
    else if (a == "--truth-out")
      truth_out = value();
    else if (a == "--truth-obs")
      truth_obs = value();
    else if (a == "--truth-px")
      truth_px = std::stod(value());
    else if (a == "--video")
      video_file = value();
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      std::cerr << "lmsckf_track: unknown argument '" << a << "'\n";
      usage();
      return 2;
    }
  }
  if (dataset.empty() || out_file.empty()) {
    usage();
    return 2;
  }
  try {
    const lmsckf::EurocDataset ds = lmsckf::EurocDataset::open(dataset);
    for (const std::string& w : ds.warnings()) std::cerr << "lmsckf_track: warning: " << w << "\n";
    const lmsckf::track::TrackerConfig cfg =
        config_file.empty() ? lmsckf::track::TrackerConfig{}
                            : lmsckf::track::TrackerConfig::fromYaml(lmsckf::ConfigNode::loadFile(config_file));
    lmsckf::track::StereoTracker tracker(ds.calibration(), cfg);
    if (gyro_bias_radps) {
      lmsckf::GyroBiasEstimate b;
      b.bias_radps = *gyro_bias_radps;
      b.valid = true;
      tracker.setGyroBias(b);
    }
#ifdef LMSCKF_TRACK_WITH_ENHANCER
    std::optional<lmsckf::enhance::StereoEnhancer> enhancer;
    if (!enhance_file.empty())
      enhancer.emplace(lmsckf::enhance::EnhanceConfig::fromYaml(lmsckf::ConfigNode::loadFile(enhance_file)));
#else
    if (!enhance_file.empty()) {
      std::cerr << "lmsckf_track: --enhance: this build has no enhancer (core/enhance StereoEnhancer missing)\n";
      return 2;
    }
#endif
#ifdef LMSCKF_TRACK_WITH_SYNTH
    std::unique_ptr<lmsckf::synth::SynthTruthChecker> truth;
    std::ofstream truth_csv, truth_obs_csv;
    if (!truth_file.empty()) {
      truth = std::make_unique<lmsckf::synth::SynthTruthChecker>(
          lmsckf::synth::SynthConfig::fromYaml(lmsckf::ConfigNode::loadFile(truth_file)), truth_px);
      if (!truth_out.empty()) {
        truth_csv.open(truth_out);
        if (!truth_csv) throw lmsckf::InputError(truth_out, "cannot open for writing");
        truth_csv << "t_ns,light,observations,bad_cam0,stereo,bad_cam1,stereo_matched,bad_cam1_now,occl_observations,"
                     "occl_bad_cam0,occl_stereo,occl_bad_cam1,bad_cam0_birth_ray,bad_cam1_birth_ray\n";
      }
      if (!truth_obs.empty()) {
        truth_obs_csv.open(truth_obs);
        if (!truth_obs_csv) throw lmsckf::InputError(truth_obs, "cannot open for writing");
        truth_obs_csv << "t_ns,id,age,u0_px,v0_px,u1_px,v1_px,err_cam0_px,err_cam1_px,err_cam1_now_px,occlusion,err_"
                         "cam0_ray_px,err_cam1_ray_px\n";
        truth->dumpObservations(&truth_obs_csv);
      }
    }
    long r_bad0 = 0, r_bad1 = 0;
    long t_obs = 0, t_bad0 = 0, t_st = 0, t_bad1 = 0, t_bad1_now = 0, o_obs = 0, o_bad0 = 0, o_st = 0, o_bad1 = 0;
    int min_stereo_lit = 1 << 30;
    std::vector<double> dark_stereo;
#else
    if (!truth_file.empty()) {
      std::cerr << "lmsckf_track: --synth-truth: this build has no core/synth\n";
      return 2;
    }
#endif
    if (!frames_dir.empty()) std::filesystem::create_directories(frames_dir);
    cv::VideoWriter video;  // opened at the first frame, when the drawing's size is known
    std::ofstream out(out_file);
    if (!out) throw lmsckf::InputError(out_file, "cannot open for writing");
    out << lmsckf::track::TrackerStats::csvHeader() << "\n";

    lmsckf::EurocPlayer player(ds);
    lmsckf::EurocPlayer::Event ev;
    lmsckf::track::TrackDrawer drawer;
    std::vector<double> t_ms, n_feat, n_stereo, epi, pred;
    long frames = 0, no_prior = 0, mono = 0;
    while (player.next(ev)) {
      if (ev.kind == lmsckf::EurocPlayer::Event::Kind::kImu) {
        if (use_imu) tracker.addImu(ev.imu);
        continue;
      }
      lmsckf::StereoImages st = ev.stereo;
#ifdef LMSCKF_TRACK_WITH_ENHANCER
      if (enhancer) st = enhancer->process(st);
#endif
      const lmsckf::FeatureFrame ff = tracker.track(st);
      const lmsckf::track::TrackerStats& s = tracker.lastStats();
      out << s.csvRow() << "\n";
      t_ms.push_back(s.time_ms);
      n_feat.push_back(s.features_out);
      n_stereo.push_back(s.features_out_stereo);
      epi.push_back(s.stereo_epipolar_px_median);
      pred.push_back(s.prediction_error_px_median);
      no_prior += (s.frame_index > 0 && !s.prior_used);
#ifdef LMSCKF_TRACK_WITH_SYNTH
      if (truth) {
        const lmsckf::synth::TruthFrameStats ts = truth->check(ff);
        t_obs += ts.observations;
        t_bad0 += ts.bad_cam0;
        t_st += ts.stereo;
        t_bad1 += ts.bad_cam1;
        t_bad1_now += ts.bad_cam1_now;
        r_bad0 += ts.bad_cam0_birth_ray;
        r_bad1 += ts.bad_cam1_birth_ray;
        o_obs += ts.occl_observations;
        o_bad0 += ts.occl_bad_cam0;
        o_st += ts.occl_stereo;
        o_bad1 += ts.occl_bad_cam1;
        if (s.frame_index > 0 && ts.light >= 0.05) min_stereo_lit = std::min(min_stereo_lit, s.stereo_matched);
        if (ts.light < 0.3) dark_stereo.push_back(s.stereo_matched);
        if (truth_csv.is_open())
          truth_csv << s.t_ns << ',' << ts.light << ',' << ts.observations << ',' << ts.bad_cam0 << ',' << ts.stereo
                    << ',' << ts.bad_cam1 << ',' << s.stereo_matched << ',' << ts.bad_cam1_now << ','
                    << ts.occl_observations << ',' << ts.occl_bad_cam0 << ',' << ts.occl_stereo << ','
                    << ts.occl_bad_cam1 << ',' << ts.bad_cam0_birth_ray << ',' << ts.bad_cam1_birth_ray << "\n";
      }
#endif
      mono += !s.has_cam1;
      if ((!frames_dir.empty() || !video_file.empty()) && frames % frames_every == 0) {
        char cap[200];
        std::snprintf(cap, sizeof cap, "t=%.3f s  features %d  stereo %d  new %d  %s%.2f ms",
                      lmsckf::toSeconds(st.t_ns), s.features_out, s.features_out_stereo, s.new_features,
                      s.prior_used ? "" : "NO PRIOR  ", s.time_ms);
        const cv::Mat drawing = drawer.draw(st, ff, cap);
        if (!frames_dir.empty()) {
          char name[64];
          std::snprintf(name, sizeof name, "/%06ld.png", frames);
          if (!cv::imwrite(frames_dir + name, drawing)) throw lmsckf::InputError(frames_dir + name, "cannot write");
        }
        if (!video_file.empty()) {
          if (!video.isOpened() && !video.open(video_file, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                               20.0 / double(frames_every), drawing.size(), drawing.channels() == 3))
            throw lmsckf::InputError(video_file, "cannot open a video writer (OpenCV/FFmpeg: MPEG-4 in .mp4 or .avi)");
          video.write(drawing);
        }
      }
      ++frames;
      if (max_frames > 0 && frames >= max_frames) break;
    }
    std::cout << "frames " << frames << ", median: features " << median(n_feat) << ", stereo-matched "
              << median(n_stereo) << ", stereo epipolar error " << median(epi) << " px, gyro-prediction error "
              << median(pred) << " px, time " << median(t_ms) << " ms; frames without prior " << no_prior
              << ", without cam1 " << mono << "\nstats: " << out_file << "\n";
    if (video.isOpened()) std::cout << "video: " << video_file << "\n";
#ifdef LMSCKF_TRACK_WITH_SYNTH
    if (truth)
      std::cout << "truth: " << t_obs << " tracked cam0 observations, " << t_bad0 << " off by > " << truth_px << " px ("
                << 100.0 * double(t_bad0) / double(std::max(1L, t_obs)) << " %); " << t_st << " stereo observations, "
                << t_bad1 << " off in cam1 (" << 100.0 * double(t_bad1) / double(std::max(1L, t_st))
                << " %); stereo-matched: min " << min_stereo_lit << " over frames with light >= 0.05, median "
                << median(dark_stereo) << " over " << dark_stereo.size() << " dark frames (light < 0.3)\n";
    if (truth) {
      auto pct = [](long a, long b) { return 100.0 * double(a) / double(std::max(1L, b)); };
      std::cout << "truth: born on an occlusion boundary: " << o_obs << " cam0 observations, " << o_bad0 << " off ("
                << pct(o_bad0, o_obs) << " %), " << o_st << " stereo, " << o_bad1 << " off (" << pct(o_bad1, o_st)
                << " %); the rest: cam0 " << pct(t_bad0 - o_bad0, t_obs - o_obs) << " %, cam1 "
                << pct(t_bad1 - o_bad1, t_st - o_st)
                << " %; stereo matches off the current cam0 pixel's point: " << t_bad1_now << " ("
                << pct(t_bad1_now, t_st) << " %)\n";
      std::cout
          << "truth: checked against the first pixel's ray only (no surface choice at occlusion boundaries): cam0 "
          << r_bad0 << " off (" << pct(r_bad0, t_obs) << " %), cam1 " << r_bad1 << " off (" << pct(r_bad1, t_st)
          << " %)\n";
      const lmsckf::synth::TruthTrackSummary ts = truth->trackSummary();
      std::cout << "truth: tracks with >= 2 checked observations: " << ts.tracks << ", RMS reprojection error > "
                << truth_px << " px: " << ts.rms_bad << " (" << pct(ts.rms_bad, ts.tracks) << " %), some observation > "
                << truth_px << " px: " << ts.any_bad << " (" << pct(ts.any_bad, ts.tracks) << " %)\n";
    }
#endif
  } catch (const std::exception& e) {
    std::cerr << "lmsckf_track: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
