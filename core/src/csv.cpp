#include "beeview/core/csv.h"

#include <sstream>

namespace beeview {

std::string trim_blanks(const std::string& v) {
  const auto b = v.find_first_not_of(" \t\r"), e = v.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
}

std::vector<std::string> csv_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) cells.push_back(trim_blanks(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // getline drops the last, empty cell
  return cells;
}

}  // namespace beeview
