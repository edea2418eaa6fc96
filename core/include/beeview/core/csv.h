// beeview core: the cells of one line of the CSV tables beeview reads (tracks,
// spectra): comma-separated, no quoting, blanks around cells ignored.
#pragma once

#include <string>
#include <vector>

namespace beeview {

// v without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trim_blanks(const std::string& v);

// The cells of `line`, each trimmed; a comma at the very end gives a last,
// empty cell ("a,b,\r" already ends in one: the "\r" cell, trimmed).
std::vector<std::string> csv_cells(const std::string& line);

}  // namespace beeview
