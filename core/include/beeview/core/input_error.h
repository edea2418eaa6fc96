// beeview: the one error type for bad input, shared by every library.
//
// Libraries never print. When input is wrong (a malformed file, a NaN, a value
// out of range) they throw InputError naming where the problem is: the file,
// the line (1-based, 0 = not applicable) and the field. Apps catch it, print
// what() and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace beeview {

class InputError : public std::runtime_error {
 public:
  // file: path or a label such as "<built-in honeybee>"; may be empty.
  // line: 1-based line number, 0 when the input has no lines (or unknown).
  // field: dotted name of the offending field ("border.lateral[3]"); may be empty.
  InputError(std::string file, int line, std::string field, const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  // The message without the location prefix.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string reason_;
};

// A bad value of an option the user gave: InputError with no file or line,
// whose field is the command-line option's name ("--samples"), also when
// Python set the value. The command line prints it the way it prints its own
// option errors; Python sees an InputError.
class OptionError : public InputError {
 public:
  OptionError(const std::string& option, const std::string& message) : InputError("", 0, option, message) {}
};

// Reads a whole file; throws InputError(path, 0, "", "cannot open ...").
std::string read_text_file(const std::string& path);

// Parses one CSV cell as a finite number (surrounding blanks ignored). Throws
// InputError(file, line, field, "missing value" / "not a finite number: '...'").
double parse_number(const std::string& cell, const std::string& file, int line, const std::string& field);

}  // namespace beeview
