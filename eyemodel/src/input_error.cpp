#include "beeview/input_error.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace beeview {
namespace {

std::string compose(const std::string& file, int line, const std::string& field,
                    const std::string& message) {
  std::string where;
  if (!file.empty()) where += file;
  if (line > 0) where += (where.empty() ? "line " : ":") + std::to_string(line);
  if (!field.empty()) where += (where.empty() ? "" : ": ") + field;
  return where.empty() ? message : where + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, int line, std::string field, const std::string& message)
    : std::runtime_error(compose(file, line, field, message)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      reason_(message) {}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, 0, "", "read error");
  return s.str();
}

double parse_number(const std::string& cell, const std::string& file, int line, const std::string& field) {
  const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
  const std::string v = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
  if (v.empty()) throw InputError(file, line, field, "missing value");
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x)) throw InputError(file, line, field, "not a finite number: '" + v + "'");
  return x;
}

}  // namespace beeview
