#include "beeview/eyemodel/species.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "beeview/core/input_error.h"
#include "beeview/core/json_reader.h"

namespace beeview::eye {

// Defined in the generated honeybee_json.cpp (from data/species/honeybee.json).
extern const char* const kHoneybeeJson;

namespace {

std::string format_number(double v, int digits = 17) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

void check_range(double v, double lo, double hi, bool lo_open, const std::string& label,
                 const std::string& field) {
  if (!std::isfinite(v))
    throw InputError(label, 0, field, "must be a finite number, got " + format_number(v));
  const bool below = lo_open ? !(v > lo) : !(v >= lo);
  if (below || v > hi) {
    throw InputError(label, 0, field,
                     "must be in " + std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
                         format_number(hi) + "], got " + format_number(v));
  }
}

// A border table: a list of [elevation_deg, azimuth_deg] pairs (checked for
// range by make_border_table, after reading).
std::vector<BorderPoint> read_points(const JsonObject& border, const char* side) {
  const JsonArray list = border.array(side, "list of [elevation_deg, azimuth_deg]");
  std::vector<BorderPoint> points;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::vector<double> p = list.numbers(i, 2, {}, "pair of numbers [elevation_deg, azimuth_deg]");
    points.push_back({p[0], p[1]});
  }
  return points;
}

// The "receptors" list: {"name", "lambda_max_nm" [, "template"]} or {"name",
// "sensitivity": "table.csv"} (relative to the species file's folder).
std::vector<spectral::ReceptorSpec> read_receptors(const JsonArray& list, const std::string& label) {
  std::vector<spectral::ReceptorSpec> out;
  if (list.empty()) list.fail("must list at least one receptor (or leave the key out)");
  const auto slash = label.find_last_of('/');
  const std::string dir = label.empty() || label[0] == '<' || slash == std::string::npos ? "" : label.substr(0, slash);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const JsonObject r = list.object(i, {"name", "lambda_max_nm", "template", "sensitivity"});
    spectral::ReceptorSpec spec;
    spec.field = list.field_of(i);
    spec.name = r.string("name");
    const bool ident = !spec.name.empty() && std::all_of(spec.name.begin(), spec.name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!ident) r.fail("name", "must be a lower-case name of letters, digits and '_' (it names output columns), got '" + spec.name + "'");
    for (const auto& o : out)
      if (o.name == spec.name) r.fail("name", "'" + spec.name + "' is already the name of another receptor");
    const bool has_lmax = r.has("lambda_max_nm"), has_table = r.has("sensitivity");
    if (has_lmax == has_table)
      r.fail("name", "give either lambda_max_nm (the Govardovskii et al. 2000 template) or sensitivity (a CSV table), not " +
                         std::string(has_lmax ? "both" : "neither"));
    if (has_lmax) {
      spec.lambda_max_nm = r.number("lambda_max_nm", JsonRange::closed(300, 700));
      const std::string tpl = r.string_or("template", "govardovskii-a1");
      if (tpl != "govardovskii-a1") r.fail("template", "unknown template '" + tpl + "' (govardovskii-a1)");
    } else {
      if (r.has("template")) r.fail("template", "a template needs lambda_max_nm, not a sensitivity table");
      std::string path = r.string("sensitivity");
      if (path.empty()) r.fail("sensitivity", "is empty: a CSV file wavelength_nm,sensitivity");
      if (path[0] != '/' && !dir.empty()) path = dir + "/" + path;
      spec.table_csv = path;
    }
    out.push_back(std::move(spec));
  }
  return out;
}

}  // namespace

BorderTable make_border_table(std::vector<BorderPoint> points, const std::string& label,
                              const std::string& field) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string pf = field + "[" + std::to_string(i) + "]";
    check_range(points[i].elevation_deg, -90, 90, false, label, pf + ".elevation_deg");
    if (!std::isfinite(points[i].azimuth_deg))
      throw InputError(label, 0, pf + ".azimuth_deg",
                       "must be a finite number, got " + format_number(points[i].azimuth_deg));
  }
  if (points.size() < 2)
    throw InputError(label, 0, field,
                     "needs at least 2 points, got " + std::to_string(points.size()));
  // Unsorted tables are accepted and sorted (stable, so errors below can name
  // the original order of equal elevations).
  std::stable_sort(points.begin(), points.end(), [](const BorderPoint& a, const BorderPoint& b) {
    return a.elevation_deg < b.elevation_deg;
  });
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].elevation_deg == points[i - 1].elevation_deg)
      throw InputError(label, 0, field,
                       "duplicate elevation " + format_number(points[i].elevation_deg) +
                           " deg (each elevation may appear once)");
  }
  return BorderTable{std::move(points)};
}

void validate_species(Species& s, const std::string& label) {
  const auto& a = s.angles;
  const std::string p = "interommatidial_deg.";
  check_range(a.h_min_deg, 0, 90, true, label, p + "h_min");
  check_range(a.h_mid_deg, 0, 90, true, label, p + "h_mid");
  check_range(a.h_max_deg, 0, 90, true, label, p + "h_max");
  check_range(a.v_min_deg, 0, 90, true, label, p + "v_min");
  check_range(a.v_max_deg, 0, 90, true, label, p + "v_max");
  // The zone routine interpolates from the minimum to the maximum (Stürzl et
  // al. 2010, Table 1): a minimum above its maximum is a typo, not an eye.
  if (a.h_min_deg > a.h_mid_deg)
    throw InputError(label, 0, p + "h_min", "must not exceed h_mid (" + format_number(a.h_min_deg, 10) + " > " +
                                                format_number(a.h_mid_deg, 10) + ")");
  if (a.v_min_deg > a.v_max_deg)
    throw InputError(label, 0, p + "v_min", "must not exceed v_max (" + format_number(a.v_min_deg, 10) + " > " +
                                                format_number(a.v_max_deg, 10) + ")");
  check_range(s.pole_guard_deg, 0, 90, false, label, "pole_guard_deg");
  check_range(s.acceptance_deg, 0, 180, true, label, "acceptance_deg");
  if (!std::isfinite(s.lateral_outside_deg))
    throw InputError(label, 0, "border.lateral_outside_deg", "must be a finite number");
  if (!std::isfinite(s.frontal_outside_deg))
    throw InputError(label, 0, "border.frontal_outside_deg", "must be a finite number");
  s.lateral = make_border_table(std::move(s.lateral.points), label, "border.lateral");
  s.frontal = make_border_table(std::move(s.frontal.points), label, "border.frontal");
}

Species parse_species_json(const std::string& text, const std::string& label) {
  const JsonReader doc(text, label);
  // Unknown keys are errors (a misspelt "acceptence_deg" must not silently
  // leave the default); keys starting with '_' are comments, "fit" is the
  // record written by eye fit-species.
  const JsonObject root = doc.root(
      {"name", "source", "interommatidial_deg", "pole_guard_deg", "acceptance_deg", "border", "receptors",
       "receptors_source", "fit"},
      "a species file");
  Species s;
  s.name = root.string("name");
  s.source = root.string_or("source", "");

  const JsonObject io = root.object("interommatidial_deg", {"h_min", "h_mid", "h_max", "v_min", "v_max"});
  s.angles.h_min_deg = io.number("h_min");
  s.angles.h_mid_deg = io.number("h_mid");
  s.angles.h_max_deg = io.number("h_max");
  s.angles.v_min_deg = io.number("v_min");
  s.angles.v_max_deg = io.number("v_max");
  s.pole_guard_deg = root.number("pole_guard_deg");
  s.acceptance_deg = root.number("acceptance_deg");

  const JsonObject b = root.object("border", {"lateral", "frontal", "lateral_outside_deg", "frontal_outside_deg"});
  s.lateral.points = read_points(b, "lateral");
  s.frontal.points = read_points(b, "frontal");
  s.lateral_outside_deg = b.number_or("lateral_outside_deg", 300.0);
  s.frontal_outside_deg = b.number_or("frontal_outside_deg", -200.0);

  if (root.has("receptors")) s.receptors = read_receptors(root.array("receptors", "list of receptor objects"), label);
  s.receptors_source = root.string_or("receptors_source", "");

  // The ranges (shared with fitted species): errors on the line of their field.
  try {
    validate_species(s, label);
  } catch (const InputError& e) {
    doc.fail(e.field(), e.reason());
  }
  return s;
}

Species load_species_file(const std::string& path) { return parse_species_json(read_text_file(path), path); }

const Species& honeybee() {
  static const Species bee = parse_species_json(kHoneybeeJson, "<built-in honeybee>");
  return bee;
}

BorderTables load_border_csv(const std::string& path) { return parse_border_csv(read_text_file(path), path); }

BorderTables parse_border_csv(const std::string& text, const std::string& label) {
  static const char* kColumns[4] = {"elevation_1_2", "azimuth_max_1_2", "elevation_3_4",
                                    "azimuth_max_3_4"};
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<BorderPoint> lateral, frontal;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank line
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    auto trim = [](std::string v) {
      const auto b = v.find_first_not_of(" \t");
      const auto e = v.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
    };
    for (auto& c : cells) c = trim(c);
    if (!header_seen) {
      if (cells.size() != 4)
        throw InputError(label, line_no, "header",
                         "expected 4 columns elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4");
      for (int i = 0; i < 4; ++i)
        if (cells[i] != kColumns[i])
          throw InputError(label, line_no, "header",
                           "column " + std::to_string(i + 1) + " must be '" + kColumns[i] +
                               "', got '" + cells[i] + "'");
      header_seen = true;
      continue;
    }
    if (cells.size() != 4)
      throw InputError(label, line_no, "",
                       "expected 4 comma-separated values, got " + std::to_string(cells.size()));
    double v[4] = {0, 0, 0, 0};
    bool present[4];
    for (int i = 0; i < 4; ++i) {
      present[i] = !cells[i].empty();
      if (!present[i]) continue;
      v[i] = parse_number(cells[i], label, line_no, kColumns[i]);
      if (i % 2 == 0 && !(v[i] >= -90 && v[i] <= 90))
        throw InputError(label, line_no, kColumns[i], "must be in [-90, 90], got " + cells[i]);
    }
    for (int half = 0; half < 2; ++half) {
      const int i = 2 * half;
      if (present[i] != present[i + 1])
        throw InputError(label, line_no, kColumns[present[i] ? i + 1 : i],
                         "missing (elevation and azimuth come in pairs)");
      if (present[i]) (half == 0 ? lateral : frontal).push_back({v[i], v[i + 1]});
    }
  }
  if (!header_seen) throw InputError(label, 0, "header", "empty file (no header line)");
  return {make_border_table(std::move(lateral), label, "lateral (elevation_1_2, azimuth_max_1_2)"),
          make_border_table(std::move(frontal), label, "frontal (elevation_3_4, azimuth_max_3_4)")};
}

}  // namespace beeview::eye
