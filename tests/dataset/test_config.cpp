#include <gtest/gtest.h>

#include "common/config.h"

namespace lmsckf {
namespace {

struct DemoConfig {
  double gain = 1.5;
  int cells = 8;
  std::string mode = "fast";
  static DemoConfig fromYaml(const ConfigNode& n) {
    DemoConfig c;
    n.readInRange("gain", c.gain, 0.0, 10.0);
    n.readInRange("cells", c.cells, 1, 64);
    n.readChoice("mode", c.mode, {"fast", "reference"});
    n.finish();
    return c;
  }
};

std::string errorOf(const std::string& yaml) {
  try {
    DemoConfig::fromYaml(ConfigNode::parse(yaml, "demo.yaml").child("demo"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsWhenAbsentAndValuesWhenPresent) {
  EXPECT_DOUBLE_EQ(DemoConfig::fromYaml(ConfigNode()).gain, 1.5);
  const DemoConfig c = DemoConfig::fromYaml(ConfigNode::parse("demo: {gain: 2.5, cells: 4}").child("demo"));
  EXPECT_DOUBLE_EQ(c.gain, 2.5);
  EXPECT_EQ(c.cells, 4);
}

TEST(Config, ErrorsNameFileAndKey) {
  EXPECT_EQ(errorOf("demo: {gain: 20}"), "demo.yaml: demo.gain: must be in [0, 10], got 20");
  EXPECT_NE(errorOf("demo: {cells: many}").find("demo.yaml: demo.cells: cannot read"), std::string::npos);
  EXPECT_NE(errorOf("demo: {mode: slow}").find("demo.mode: must be one of {fast, reference}"), std::string::npos);
  EXPECT_NE(errorOf("demo: {gian: 1}").find("demo.gian: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("demo: {gain: .nan}").find("demo.gain: is NaN"), std::string::npos);
  EXPECT_NE(errorOf("demo: [1, 2]").find("demo: must be a map"), std::string::npos);
}

TEST(Config, AMovedKeySaysWhereItWent) {
  const ConfigNode n = ConfigNode::parse("still_window_s: 1\nother: 2\n", "old.yaml");
  EXPECT_NO_THROW(n.rejectMoved("still_block_s", "stillness", "block_s"));  // absent: nothing to say
  try {
    n.rejectMoved("still_window_s", "stillness", "window_s", "seconds");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "old.yaml: still_window_s: moved to the stillness sub-map: stillness: {window_s: ...} (seconds)");
  }
}

TEST(Config, FileErrorsNameTheFile) {
  EXPECT_THROW(ConfigNode::loadFile("/nonexistent/x.yaml"), ConfigError);
  try {
    ConfigNode::parse("a: [1, 2", "broken.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.yaml: YAML syntax error"), std::string::npos);
  }
}

}  // namespace
}  // namespace lmsckf
