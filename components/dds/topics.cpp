#include "dds/topics.h"

#include "common/error.h"

namespace lmsckf::dds {

std::string rosTopic(const std::string& ros_name) {
  std::string n = ros_name;
  if (!n.empty() && n.front() == '/') n.erase(0, 1);
  if (n.empty()) throw InputError("topic", "empty topic name '" + ros_name + "'");
  if (n.back() == '/' || n.find("//") != std::string::npos)
    throw InputError("topic", "malformed topic name '" + ros_name + "'");
  if (n.rfind("rt/", 0) == 0) throw InputError("topic", "'" + ros_name + "' already has the DDS prefix rt/");
  return "rt/" + n;
}

void Remaps::add(const std::string& rule) {
  const auto pos = rule.find(":=");
  if (pos == std::string::npos || pos == 0 || pos + 2 >= rule.size())
    throw InputError("remap", "expected from:=to, got '" + rule + "'");
  map_[rule.substr(0, pos)] = rule.substr(pos + 2);
}

std::string Remaps::resolve(const std::string& ros_name) const {
  const auto it = map_.find(ros_name);
  return it == map_.end() ? ros_name : it->second;
}

}  // namespace lmsckf::dds
