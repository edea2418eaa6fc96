#include "beeview/input_error.h"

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

}  // namespace beeview
