#include "common/config.h"

#include <fstream>

namespace lmsckf {

ConfigNode::ConfigNode() : ConfigNode(YAML::Node(YAML::NodeType::Map), "<defaults>", "") {}

ConfigNode::ConfigNode(YAML::Node node, std::string source, std::string path)
    : node_(node),
      source_(std::move(source)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigNode ConfigNode::loadFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open configuration file");
  try {
    YAML::Node n = YAML::LoadFile(file);
    if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError(file + ": top level must be a map of keys");
    return ConfigNode(n, file, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": YAML syntax error: " + e.what());
  }
}

ConfigNode ConfigNode::parse(const std::string& yaml_text, const std::string& source) {
  try {
    YAML::Node n = YAML::Load(yaml_text);
    if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError(source + ": top level must be a map of keys");
    return ConfigNode(n, source, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": YAML syntax error: " + e.what());
  }
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key];
}

ConfigNode ConfigNode::child(const std::string& key) const {
  used_->insert(key);
  if (!has(key)) return ConfigNode(YAML::Node(YAML::NodeType::Map), source_, keyPath(key));
  const YAML::Node c = node_[key];
  if (!c.IsMap()) fail(key, "must be a map of keys");
  return ConfigNode(c, source_, keyPath(key));
}

void ConfigNode::readChoice(const std::string& key, std::string& value, const std::vector<std::string>& allowed) const {
  read(key, value);
  for (const auto& a : allowed)
    if (a == value) return;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of {" + list + "}, got '" + value + "'");
}

void ConfigNode::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!used_->count(k)) fail(k, "unknown key (misspelt, or not a parameter of this module)");
  }
}

void ConfigNode::rejectMoved(const std::string& old_key, const std::string& sub_map, const std::string& key,
                             const std::string& note) const {
  if (!has(old_key)) return;
  fail(old_key, "moved to the " + sub_map + " sub-map: " + sub_map + ": {" + key + ": ...}" +
                    (note.empty() ? "" : " (" + note + ")"));
}

void ConfigNode::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(source_ + ": " + keyPath(key) + ": " + what);
}

}  // namespace lmsckf
