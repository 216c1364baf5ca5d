#pragma once
// Errors for bad input. Every message names the input (file, key, topic) and,
// where it has one, the line, so a user can find and fix it.
#include <stdexcept>
#include <string>

namespace lmsckf {

/// What is wrong with one input item (a CSV row, an image, a message). The
/// input policy (pipeline/input_guard.h) drops and counts an item with any
/// fault but kUnspecified; kUnspecified (a missing file, an unreadable
/// calibration, ...) means the input as a whole cannot be used.
enum class InputFault {
  kUnspecified,
  kNonFinite,    ///< NaN/Inf in a sample or message
  kOutOfOrder,   ///< stamp not after the previous one (duplicates included)
  kMalformed,    ///< unparsable row or field, bad stamp, duplicate ids
  kUndecodable,  ///< an image file that is missing, truncated or not an image
  kWrongFormat,  ///< wrong encoding, pixel type, size or step
};

/// Snake-case name for logs and status keys ("non_finite", ...).
inline const char* toString(InputFault f) {
  switch (f) {
    case InputFault::kNonFinite:
      return "non_finite";
    case InputFault::kOutOfOrder:
      return "out_of_order";
    case InputFault::kMalformed:
      return "malformed";
    case InputFault::kUndecodable:
      return "undecodable";
    case InputFault::kWrongFormat:
      return "wrong_format";
    case InputFault::kUnspecified:
      break;
  }
  return "other";
}

/// Malformed or missing input: a file, a CSV row, an image, a message.
class InputError : public std::runtime_error {
 public:
  /// what() is "source: what"; `source` names the file, topic or stream.
  InputError(const std::string& source, const std::string& what, InputFault fault = InputFault::kUnspecified)
      : std::runtime_error(source + ": " + what), source_(source), fault_(fault) {}
  /// As above with a 1-based line number: "source:line: what".
  InputError(const std::string& source, long line, const std::string& what, InputFault fault = InputFault::kUnspecified)
      : std::runtime_error(source + ":" + std::to_string(line) + ": " + what), source_(source), fault_(fault) {}
  const std::string& source() const { return source_; }
  InputFault fault() const { return fault_; }

 private:
  std::string source_;
  InputFault fault_;
};

/// A configuration value that is missing, of the wrong type or out of range.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace lmsckf
