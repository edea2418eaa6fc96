#include "beeview/core/input_error.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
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
  // A folder, FIFO or device (/dev/zero) is not a text file, and reading one may never end.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError(path, 0, "", "not a regular file");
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
  // strtod, not stod: stod throws on values that underflow to subnormals
  // (1e-320 is a valid, tiny number); overflow gives inf and is refused below.
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  const std::size_t used = static_cast<std::size_t>(end - v.c_str());
  if (used != v.size() || !std::isfinite(x)) throw InputError(file, line, field, "not a finite number: '" + v + "'");
  return x;
}

}  // namespace beeview
