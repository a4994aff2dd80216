// Line and field handling shared by the text readers (CSV, LAMMPS dumps) and the spec parser:
// a line reader that knows where it is for error messages, field splitting, and strict number
// parsing. Parsing is locale-independent (std::from_chars), so a German locale does not turn
// "0.5" into an error, and it is strict: "12abc" is not 12.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vki {

class LineReader {
 public:
  // Throws UsageError naming the path when the file cannot be opened.
  explicit LineReader(const std::string& path);

  // Reads the next line without its end of line ("\n" or "\r\n"); false at the end of the file.
  bool next(std::string& line);

  const std::string& path() const { return path_; }
  // "path:line" of the line last read, for messages.
  std::string where() const;

 private:
  std::ifstream in_;
  std::string path_;
  std::size_t line_number_ = 0;
};

std::string_view trim(std::string_view text);

// Splits on every separator, keeping blanks and empty fields: "a, b," on ',' gives
// {"a", " b", ""}.
void split(std::string_view line, char separator, std::vector<std::string_view>& fields);
// Splits on runs of spaces and tabs; leading and trailing blanks give no empty fields.
void split_blanks(std::string_view line, std::vector<std::string_view>& fields);

// The whole text as a double, or nothing. Accepts what std::from_chars does (including "nan"
// and "inf") plus one leading '+', since spreadsheets write "+1.5".
std::optional<double> parse_double(std::string_view text);
// The whole text as a decimal unsigned integer, or nothing (no sign, no blanks, no overflow).
std::optional<std::uint64_t> parse_uint(std::string_view text);

// "a, b, c" for messages that list what a header has.
std::string join_names(const std::vector<std::string>& names);

}  // namespace vki
