#pragma once
// Errors for bad input. Every message names the input (file, key, topic) and,
// where it has one, the line, so a user can find and fix it.
#include <stdexcept>
#include <string>

namespace lmsckf {

/// Malformed or missing input: a file, a CSV row, an image, a message.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source, const std::string& what)
      : std::runtime_error(source + ": " + what), source_(source) {}
  InputError(const std::string& source, long line, const std::string& what)
      : std::runtime_error(source + ":" + std::to_string(line) + ": " + what), source_(source) {}
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

/// A configuration value that is missing, of the wrong type or out of range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lmsckf
