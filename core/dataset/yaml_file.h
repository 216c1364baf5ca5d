#pragma once
// Writing calibration YAML files (lmsckf's one-file format, Kalibr's): every
// double with 17 significant digits, so that a file loads back bit-identical.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>

namespace lmsckf {

/// A flow-style ("[a, b, c]") sequence of numbers.
YAML::Node flowSequence(std::initializer_list<double> values);
/// Writes `header` (comment lines, may be empty) then `root`; throws InputError(file).
void writeYamlFile(const std::string& file, const YAML::Node& root, const std::string& header = "");

}  // namespace lmsckf
