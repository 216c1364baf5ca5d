// lmsckf_run's engine (pipeline/sequence_run.h) on real EuRoC data with bad
// items in it: a truncated PNG, a NaN gyro sample, an out-of-order IMU stamp.
// Each is dropped, counted and named, and the run equals the run on the same
// sequence with those items removed (bit for bit); --strict stops at the
// first and keeps what it computed; a stop request ends the run with its result.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/test_paths.h"
#include "dataset/sequence_source.h"
#include "faulty_dataset.h"
#include "pipeline/sequence_run.h"

namespace lmsckf::pipeline {
namespace {

using test::FaultyDataset;

struct RunOutput {
  SequenceRunResult result;
  std::vector<std::string> log;
  std::vector<size_t> features;  ///< per processed frame
};

RunOutput runOn(const std::string& dir, bool strict = false, int64_t end_ns = INT64_MAX, size_t stop_after = 0) {
  const EurocFolderSource source(dir);
  SequencePlayer::Options po;
  po.end_ns = end_ns;
  const auto player = source.play(po);
  Pipeline pipe(source.dataset().calibration(), PipelineConfig{});
  RunOutput r;
  SequenceRunOptions o;
  o.strict = strict;
  o.imu_source = source.dataset().imuCsv();
  o.width = source.dataset().calibration().cam0.model.width();
  o.height = source.dataset().calibration().cam0.model.height();
  o.log = [&](const std::string& l) { r.log.push_back(l); };
  o.on_frame = [&](const FrameResult& f) { r.features.push_back(f.features); };
  if (stop_after > 0) o.stop_requested = [&] { return r.features.size() >= stop_after; };
  r.result = runSequence(*player, pipe, o);
  return r;
}

void expectSameTrajectory(const std::vector<GroundTruthSample>& a, const std::vector<GroundTruthSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].t_ns, b[k].t_ns);
    EXPECT_EQ(a[k].p_W_B, b[k].p_W_B) << "pose " << k;
    EXPECT_EQ(a[k].q_W_B_hamilton.coeffs(), b[k].q_W_B_hamilton.coeffs()) << "pose " << k;
  }
}

bool contains(const std::vector<std::string>& log, const std::string& a, const std::string& b) {
  for (const auto& l : log)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

/// The three faults of the issue in a copy of `src`: frame `bad_frame`'s cam0
/// PNG truncated, IMU data line `nan_line` with a NaN gyro x, line `ooo_line`
/// stamped 1 ms before the line above it. `removed`: those items deleted instead.
struct Faults {
  size_t bad_frame, nan_line, ooo_line;
  std::string png;  ///< the truncated file's name
  void apply(FaultyDataset& d, bool removed) {
    const auto cam0 = d.lines("cam0/data.csv");
    const std::string row = cam0.at(bad_frame + 1);  // + header, 1-based
    png = row.substr(row.find(',') + 1);
    auto imu = d.lines("imu0/data.csv");
    if (removed) {
      d.removeLine("imu0/data.csv", ooo_line);  // the later line first: line numbers stay valid
      d.removeLine("imu0/data.csv", nan_line);
      d.removeLine("cam0/data.csv", bad_frame + 2);
      return;
    }
    d.truncateImage("cam0/data/" + png);
    std::string nan = imu.at(nan_line - 1);
    const size_t c1 = nan.find(','), c2 = nan.find(',', c1 + 1);
    d.setLine("imu0/data.csv", nan_line, nan.substr(0, c1 + 1) + "nan" + nan.substr(c2));
    const std::string prev = imu.at(ooo_line - 2), cur = imu.at(ooo_line - 1);
    const int64_t t_prev = std::stoll(prev.substr(0, prev.find(',')));
    d.setLine("imu0/data.csv", ooo_line, std::to_string(t_prev - 1'000'000) + cur.substr(cur.find(',')));
  }
};

TEST(SequenceRun, BadItemsAreDroppedCountedNamedAndTheRunEqualsOneWithoutThem) {
  const std::string src = test::testDataDir() + "/euroc_v101_excerpt";
  // 6 frames at 20 Hz, IMU at 200 Hz: frame 3 is at IMU line 32 (header = line 1).
  Faults f{3, 12, 24, ""};
  FaultyDataset bad(src, "bad"), removed(src, "removed");
  f.apply(bad, false);
  f.apply(removed, true);
  const RunOutput b = runOn(bad.dir()), r = runOn(removed.dir());
  EXPECT_EQ(b.result.end, SequenceRunResult::End::kComplete) << b.result.message;
  EXPECT_EQ(b.result.frames, 5u);
  EXPECT_EQ(b.result.dropped, 3u);
  EXPECT_EQ(b.result.dropped_summary, "3 (non_finite 1, out_of_order 1, undecodable 1)");
  ASSERT_EQ(b.log.size(), 3u);
  EXPECT_TRUE(contains(b.log, "imu0/data.csv:12:", "non-finite w_x")) << b.log[0];
  EXPECT_TRUE(contains(b.log, "imu0/data.csv:24:", "does not increase")) << b.log[1];
  EXPECT_TRUE(contains(b.log, f.png, "cannot decode")) << b.log[2];
  EXPECT_EQ(r.result.dropped, 0u);
  EXPECT_EQ(b.features, r.features);
  EXPECT_GT(b.features.back(), 50u);  // the tracker really ran
  expectSameTrajectory(b.result.trajectory, r.result.trajectory);
}

TEST(SequenceRun, StrictStopsAtTheFirstBadItemAndKeepsWhatItComputed) {
  const std::string src = test::testDataDir() + "/euroc_v101_excerpt";
  Faults f{3, 40, 50, ""};  // the truncated frame (IMU line 32) comes first in the stream
  FaultyDataset bad(src, "strict");
  f.apply(bad, false);
  const RunOutput all = runOn(src);
  const RunOutput s = runOn(bad.dir(), /*strict=*/true);
  EXPECT_EQ(s.result.end, SequenceRunResult::End::kBadInput);
  EXPECT_NE(s.result.message.find(f.png), std::string::npos) << s.result.message;
  EXPECT_EQ(s.result.dropped, 1u);
  ASSERT_EQ(s.log.size(), 1u);
  EXPECT_EQ(s.log[0].rfind("stopped at undecodable: ", 0), 0u) << s.log[0];
  // Frames 0-2 were processed, as in the good run.
  ASSERT_EQ(s.result.frames, 3u);
  EXPECT_EQ(s.features, std::vector<size_t>(all.features.begin(), all.features.begin() + 3));
  EXPECT_EQ(s.result.decode_cpu_ms.size(), 3u);
}

TEST(SequenceRun, StopRequestEndsTheRunWithWhatItComputed) {
  const RunOutput all = runOn(test::testDataDir() + "/euroc_v101_excerpt");
  const RunOutput s = runOn(test::testDataDir() + "/euroc_v101_excerpt", false, INT64_MAX, 2);
  EXPECT_EQ(all.result.end, SequenceRunResult::End::kComplete);
  EXPECT_EQ(all.result.frames, 6u);
  EXPECT_EQ(s.result.end, SequenceRunResult::End::kInterrupted);
  EXPECT_EQ(s.result.frames, 2u);
  EXPECT_EQ(s.features, std::vector<size_t>(all.features.begin(), all.features.begin() + 2));
}

TEST(SequenceRun, RealV101WithFaultsGivesTheTrajectoryWithoutThemAndStrictItsPrefix) {
  LMSCKF_REQUIRE_SHARED_DATA(shared);
  const std::string src = shared + "/euroc_v101_micro";
  // Frame 40 truncated; a NaN gyro sample at 1.0 s, an out-of-order stamp at 3.5 s (200 Hz, header = line 1).
  Faults f{40, 202, 702, ""};
  FaultyDataset bad(src, "v101_bad"), removed(src, "v101_removed");
  f.apply(bad, false);
  f.apply(removed, true);
  const int64_t end_ns = [&] {
    const EurocDataset d = EurocDataset::open(src);
    return d.cam0().back().t_ns;  // the IMU goes on for 145 s; the images stop at 4.7 s
  }();
  const RunOutput b = runOn(bad.dir(), false, end_ns), r = runOn(removed.dir(), false, end_ns);
  EXPECT_EQ(b.result.end, SequenceRunResult::End::kComplete) << b.result.message;
  EXPECT_EQ(b.result.dropped_summary, "3 (non_finite 1, out_of_order 1, undecodable 1)");
  EXPECT_GE(b.result.trajectory.size(), 70u);
  expectSameTrajectory(b.result.trajectory, r.result.trajectory);
  const RunOutput s = runOn(bad.dir(), true, end_ns);
  EXPECT_EQ(s.result.end, SequenceRunResult::End::kBadInput);
  EXPECT_NE(s.result.message.find("imu0/data.csv:202"), std::string::npos) << s.result.message;
  ASSERT_GT(s.result.frames, 0u);
  ASSERT_LE(s.result.trajectory.size(), b.result.trajectory.size());
  expectSameTrajectory(s.result.trajectory,
                       std::vector<GroundTruthSample>(b.result.trajectory.begin(),
                                                      b.result.trajectory.begin() + s.result.trajectory.size()));
}

}  // namespace
}  // namespace lmsckf::pipeline
