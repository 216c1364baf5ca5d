// loadTrajectory and the lmsckf_eval command line, end to end on files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/test_paths.h"
#include "eval/trajectory.h"
#include "eval_test_util.h"

namespace lmsckf::eval {
namespace {

namespace fs = std::filesystem;

std::vector<GroundTruthSample> toSamples(const Trajectory& t) {
  std::vector<GroundTruthSample> out;
  for (const StampedPose& p : t) {
    GroundTruthSample s;
    s.t_ns = p.t_ns;
    s.p_W_B = p.p_W_B;
    s.q_W_B_hamilton = p.q_W_B_hamilton;
    out.push_back(s);
  }
  return out;
}

class EvalFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lmsckf_eval_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    gt_ = test::makeFlight(1000);
    Trajectory est;
    for (size_t k = 0; k < gt_.size(); k += 5) est.push_back(gt_[k]);
    est = test::transformed(est, Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                            Eigen::Vector3d(1, 2, 3));
    test::addSphericalNoise(est, 0.04, 11);
    writeTum((dir_ / "gt.txt").string(), toSamples(gt_));
    writeTum((dir_ / "est.tum").string(), toSamples(est));
  }
  void TearDown() override { fs::remove_all(dir_); }

  int runTool(const std::string& args, std::string& out) {
    const std::string bin = lmsckf::test::binDir() + "/lmsckf_eval";
    const std::string cmd = bin + " " + args + " > " + (dir_ / "out.txt").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(dir_ / "out.txt");
    std::stringstream ss;
    ss << in.rdbuf();
    out = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  fs::path dir_;
  Trajectory gt_;
};

TEST_F(EvalFiles, LoadsTumAndEurocFolder) {
  const Trajectory t = loadTrajectory((dir_ / "gt.txt").string());
  ASSERT_EQ(t.size(), gt_.size());
  EXPECT_NEAR((t[10].p_W_B - gt_[10].p_W_B).norm(), 0.0, 1e-5);
  // A folder without ground truth names what it looked for.
  try {
    loadTrajectory(dir_.string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("state_groundtruth_estimate0"), std::string::npos);
  }
  EXPECT_THROW(loadTrajectory((dir_ / "missing.tum").string()), InputError);
}

TEST_F(EvalFiles, ToolPrintsTablesForSeveralSequences) {
  std::string out;
  const std::string est = (dir_ / "est.tum").string(), gt = (dir_ / "gt.txt").string();
  std::ofstream((dir_ / "list.txt").string()) << "# name est gt\nlisted " << est << " " << gt << "\n";
  const int rc = runTool("--est " + est + " --gt " + gt + " --name first --list " + (dir_ / "list.txt").string() +
                             " --align se3 --csv " + (dir_ / "r.csv").string(),
                         out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("| first | 200 | "), std::string::npos) << out;
  EXPECT_NE(out.find("| listed | 200 | "), std::string::npos) << out;
  EXPECT_NE(out.find("| **mean** |"), std::string::npos) << out;
  EXPECT_NE(out.find("RPE"), std::string::npos) << out;
  std::ifstream csv(dir_ / "r.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(row.rfind("first,se3,200,", 0), 0u) << row;
  // ATE RMSE column (7th) equals the injected 4 cm.
  std::stringstream ss(row);
  std::string cell;
  for (int k = 0; k < 7; ++k) std::getline(ss, cell, ',');
  EXPECT_NEAR(std::stod(cell), 0.04, 0.002);
}

TEST_F(EvalFiles, ToolRejectsBadInputClearly) {
  std::string out;
  EXPECT_EQ(runTool("--est " + (dir_ / "nope.tum").string() + " --gt " + (dir_ / "gt.txt").string(), out), 1);
  EXPECT_NE(out.find("nope.tum: no such file"), std::string::npos) << out;
  EXPECT_EQ(
      runTool("--est " + (dir_ / "est.tum").string() + " --gt " + (dir_ / "gt.txt").string() + " --align 4dof", out),
      1);
  EXPECT_NE(out.find("unknown alignment '4dof'"), std::string::npos) << out;
  // Ground truth that does not overlap the estimate in time.
  Trajectory late = gt_;
  for (StampedPose& p : late) p.t_ns += 100'000'000'000;
  writeTum((dir_ / "late.txt").string(), toSamples(late));
  EXPECT_EQ(runTool("--est " + (dir_ / "est.tum").string() + " --gt " + (dir_ / "late.txt").string(), out), 1);
  EXPECT_NE(out.find("only 0 of 200 estimated poses"), std::string::npos) << out;
  EXPECT_EQ(runTool("--bogus", out), 2);
}

}  // namespace
}  // namespace lmsckf::eval
