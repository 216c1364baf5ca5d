#pragma once
// YAML configuration access with errors that name the file and the key.
//
// Each module has one Config struct and a `fromYaml(const ConfigNode&)` that
// reads its keys (defaults = the struct's initializers, which work on EuRoC),
// validates them, and calls `finish()` so that a misspelt key is an error
// rather than silently ignored.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"

namespace lmsckf {

/// One YAML map with its origin (file, dotted key path) for error messages, and the set of keys read from it so
/// that finish() can reject the others. Copies share that set; child() starts its own. Cheap to copy (yaml-cpp
/// nodes are reference-counted); not thread-safe. Every error is a ConfigError naming the file and, where there is one,
/// the key.
class ConfigNode {
 public:
  /// An empty map (every key absent: all defaults).
  ConfigNode();
  /// `node` as read from `source` (file name for messages) at the dotted key `path` ("" at the top level).
  ConfigNode(YAML::Node node, std::string source, std::string path);

  /// Loads a YAML file; throws ConfigError naming the file on I/O or syntax errors or a top level that is not a
  /// map (an empty file is an empty map).
  static ConfigNode loadFile(const std::string& file);
  /// Parses YAML text (tests, embedded defaults); `source` names it in errors. Throws ConfigError on a syntax
  /// error or a top level that is not a map (an empty text is an empty map).
  static ConfigNode parse(const std::string& yaml_text, const std::string& source = "<string>");

  bool has(const std::string& key) const;
  /// A sub-map, marked as read here; absent keys give an empty map (all defaults); a value that is not a map
  /// throws ConfigError.
  ConfigNode child(const std::string& key) const;

  /// Reads `key` into `value` if present (keeps the default otherwise) and marks it read. Throws ConfigError if
  /// the value does not convert to T or, for floating-point T, is NaN.
  template <typename T>
  void read(const std::string& key, T& value) const;
  /// Reads a required key; throws ConfigError if it is absent.
  template <typename T>
  T require(const std::string& key) const;

  /// read() then checks lo <= value <= hi (also on the default); the message names the key and the range.
  template <typename T>
  void readInRange(const std::string& key, T& value, T lo, T hi) const {
    read(key, value);
    if (!(value >= lo && value <= hi)) {
      std::ostringstream os;
      os << "must be in [" << lo << ", " << hi << "], got " << value;
      fail(key, os.str());
    }
  }
  /// Reads a string that must be one of `allowed`.
  void readChoice(const std::string& key, std::string& value, const std::vector<std::string>& allowed) const;

  /// Throws ConfigError for every key of this map that no read() asked for.
  void finish() const;
  /// A key of earlier parameter files that now lives in a sub-map: if `old_key` is present, throws
  /// "moved to the SUB sub-map: SUB: {KEY: ...}" (and " (note)" when `note` is not empty) instead of the
  /// plain "unknown key" that finish() would give.
  void rejectMoved(const std::string& old_key, const std::string& sub_map, const std::string& key,
                   const std::string& note = "") const;

  /// Throws ConfigError "source: path.key: what".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  /// The dotted path of `key` below the top level ("a.b.key").
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  /// File name (or "<string>", "<defaults>") used in messages.
  const std::string& source() const { return source_; }
  /// The underlying node, for readers of structured values (lists, matrices); reads through it are not recorded.
  const YAML::Node& raw() const { return node_; }

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
};

template <typename T>
void ConfigNode::read(const std::string& key, T& value) const {
  used_->insert(key);
  if (!node_.IsMap() || !node_[key]) return;
  const YAML::Node v = node_[key];
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    std::ostringstream os;
    os << "cannot read value '" << YAML::Dump(v) << "' as the expected type";
    fail(key, os.str());
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(value)) fail(key, "is NaN");
  }
}

template <typename T>
T ConfigNode::require(const std::string& key) const {
  if (!has(key)) fail(key, "is required but missing");
  T value{};
  read(key, value);
  return value;
}

}  // namespace lmsckf
