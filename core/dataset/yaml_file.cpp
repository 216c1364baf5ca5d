#include "dataset/yaml_file.h"

#include <fstream>

#include "common/error.h"

namespace lmsckf {

YAML::Node flowSequence(std::initializer_list<double> values) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double x : values) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

void writeYamlFile(const std::string& file, const YAML::Node& root, const std::string& header) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  std::ofstream os(file);
  if (!os) throw InputError(file, "cannot write calibration file");
  os << header << e.c_str() << "\n";
  if (!os) throw InputError(file, "write failed");
}

}  // namespace lmsckf
