#pragma once
// Field splitting and strict number parsing for the dataset's text files.
// Every failure names the file and the line.
#include <cstdint>
#include <string>
#include <vector>

namespace lmsckf::csv {

/// Strips a trailing '\r' (CRLF files) and surrounding blanks.
std::string trim(const std::string& s);
/// True for blank lines and '#' comment/header lines.
bool isCommentOrBlank(const std::string& line);
/// Splits on `sep` (',' for CSV); with sep == ' ' splits on any run of blanks.
std::vector<std::string> split(const std::string& line, char sep);
/// Whole-field parses; throw InputError(file, line, ...) naming the column,
/// with fault kMalformed (empty, not a number) or kNonFinite (NaN, Inf).
int64_t parseInt64(const std::string& field, const std::string& file, long line, const char* column);
/// Decimal seconds ("1403715524.90714", "1.5e3") to integer nanoseconds,
/// exact for plain decimals (a double alone loses ~100 ns at EuRoC epochs).
int64_t parseSecondsToNs(const std::string& field, const std::string& file, long line, const char* column);
/// A finite decimal number; throws InputError naming file, line and column otherwise.
double parseDouble(const std::string& field, const std::string& file, long line, const char* column);

}  // namespace lmsckf::csv
