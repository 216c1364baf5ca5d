#pragma once
// Where tests find their data. Bundled data lives in tests/data (always
// present). The larger real third-party data in ../shared/data (beside the
// checkout) exists only for developers and CI: tests that need it skip when
// it is absent, so a fresh clone passes on its own.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace lmsckf::test {

inline std::string testDataDir() {
  return LMSCKF_TEST_DATA_DIR;
}
inline std::string binDir() {
  return LMSCKF_BIN_DIR;
}

/// ../shared/data beside the checkout, or $LMSCKF_SHARED_DATA; "" when absent.
inline std::string sharedDataDir() {
  if (const char* env = std::getenv("LMSCKF_SHARED_DATA")) {
    if (std::filesystem::is_directory(env)) return env;
  }
  const std::filesystem::path p = std::filesystem::path(LMSCKF_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::is_directory(p) ? std::filesystem::canonical(p).string() : std::string();
}

}  // namespace lmsckf::test

/// Skips the current test when ../shared/data is not there.
#define LMSCKF_REQUIRE_SHARED_DATA(var)                    \
  const std::string var = ::lmsckf::test::sharedDataDir(); \
  if (var.empty()) GTEST_SKIP() << "../shared/data not present (fresh clone)"
