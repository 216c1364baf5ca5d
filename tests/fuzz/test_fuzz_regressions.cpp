// Replays the fuzz corpus (tests/fuzz/corpus/<entry>/) and every input a
// fuzzer once crashed on (tests/fuzz/regressions/<entry>/) through the same
// entry points as the fuzz targets, in the normal build: a fixed crash stays
// fixed without clang or libFuzzer. Seeds named ok_* are valid inputs and
// must be accepted (a corpus the readers reject would fuzz nothing but the
// error paths); a regression input is named accept_* or reject_* by what the
// fixed reader does with it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>

#include "fuzz_entries.h"

namespace lmsckf::fuzz {

// gtest prints a failing parameter with this instead of its bytes.
void PrintTo(const Entry& e, std::ostream* os) {
  *os << e.name;
}

namespace {
namespace fs = std::filesystem;

std::vector<uint8_t> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fs::path kFuzzDir = fs::path(LMSCKF_SOURCE_DIR) / "tests" / "fuzz";

class FuzzReplay : public ::testing::TestWithParam<Entry> {};

TEST_P(FuzzReplay, CorpusSeedsAreAcceptedOrCleanlyRejected) {
  const Entry& entry = GetParam();
  const auto seeds = filesIn(kFuzzDir / "corpus" / entry.name);
  ASSERT_FALSE(seeds.empty()) << "no seed corpus for " << entry.name;
  size_t valid = 0;
  for (const fs::path& f : seeds) {
    const auto bytes = readBytes(f);
    bool ok = false;
    ASSERT_NO_THROW(ok = entry.run(bytes.data(), bytes.size())) << f;
    if (f.filename().string().rfind("ok_", 0) == 0) {
      EXPECT_TRUE(ok) << f << " is a valid input and must be accepted";
      ++valid;
    }
  }
  EXPECT_GE(valid, 1u) << "the corpus of " << entry.name << " needs at least one valid (ok_*) seed";
}

TEST_P(FuzzReplay, FormerCrashesAreRejectedCleanly) {
  const Entry& entry = GetParam();
  for (const fs::path& f : filesIn(kFuzzDir / "regressions" / entry.name)) {
    const auto bytes = readBytes(f);
    bool ok = false;
    ASSERT_NO_THROW(ok = entry.run(bytes.data(), bytes.size())) << f;
    const std::string name = f.filename().string();
    ASSERT_TRUE(name.rfind("accept_", 0) == 0 || name.rfind("reject_", 0) == 0)
        << f << ": name it accept_* or reject_*";
    EXPECT_EQ(ok, name.rfind("accept_", 0) == 0) << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Entries, FuzzReplay, ::testing::ValuesIn(entries()),
                         [](const ::testing::TestParamInfo<Entry>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace lmsckf::fuzz
