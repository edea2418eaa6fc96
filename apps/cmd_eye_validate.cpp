// beeview eye validate: how well the model eye (and, with --against, a real
// eye) matches measurements. Writes OUTDIR/validation.md, validation.json and
// PNG plots; definitions in docs/validation.md.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/border.h"
#include "beeview/eyemodel/eye_alignment.h"
#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/eye_metrics.h"
#include "beeview/core/input_error.h"
#include "cli_common.h"
#include "subprocess.h"

namespace beeview::app {

extern const char* const kPlotValidateScript;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Measuring (measure_eye, measure_model, measure_real: the numbers into plain
// structs), formatting (validation_json_of, plot_json_of, markdown_of: the
// files' contents), writing (commit_outputs) and reporting (Progress: the
// lines on standard error) are separate functions; the command's callback
// only connects them. Definitions of the quantities: docs/validation.md.

constexpr double kBandDeg = 10.0;          // elevation bands of the tables
constexpr double kProfileStepDeg = 1.0;    // widths vs elevation
constexpr double kDensityBinDeg = 10.0;    // density maps: 10 x 10 degrees
constexpr double kRealOutlineBandDeg = 2.0;  // outline bands of unstructured (real) eyes

// ---- Measuring ----

// Median over ommatidia of the median angle to the 6 nearest neighbours (degrees).
double median_spacing_deg(const std::vector<eye::Direction>& eye) {
  const auto index = eye::direction_index(eye);
  std::vector<double> m;
  m.reserve(eye.size());
  for (std::size_t i = 0; i < eye.size(); ++i) {
    const auto nn = index.k_nearest(index.vector(i), 6, i);
    if (nn.size() < 6) continue;
    m.push_back(0.5 * (nn[2].second + nn[3].second));
  }
  if (m.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(m.begin(), m.begin() + static_cast<long>(m.size() / 2), m.end());
  return m[m.size() / 2];
}

// Everything measured on one eye (right eye + left eye in the head frame).
struct EyeReport {
  std::string name;  // "linear", ..., or the .eye file
  std::vector<eye::Direction> right, left;
  std::vector<int> zone;  // per right-eye ommatidium
  std::array<std::size_t, 4> zones{};
  eye::EyeOutline outline;
  eye::OutlineDistances distances;
  eye::BinocularField field;
  std::vector<eye::DensityBin> density;
  std::vector<eye::DensityBand> density_bands;
  double spacing_deg = 0;
  // Model eyes: the interpolated border, for the plots.
  std::vector<double> curve_e, curve_lateral, curve_frontal;
};

// The real eye (--against): aligned to the reference model eye, then measured
// like the model eyes.
struct RealEye {
  std::string file;              // as given to --against
  std::string reference_border;  // the model eye it is aligned to
  eye::AlignedEye aligned;
  eye::AlignmentProfile profile;  // the objectives over a pitch scan
  EyeReport report;
};

// What validation.md, validation.json and the plots say.
struct Validation {
  std::string species;       // the species' name
  std::string profile;       // of the zone routine
  std::string zone3_factor;  // the zone 3 rule used
  std::string border_label;  // where the border points come from
  std::vector<EyeReport> models;  // one per border method
  std::unique_ptr<RealEye> real;  // with --against
};

EyeReport measure_eye(const std::string& name, std::vector<eye::Direction> right, std::vector<eye::Direction> left,
                      double outline_band_deg, const eye::Species& species) {
  EyeReport r;
  r.name = name;
  r.right = std::move(right);
  r.left = std::move(left);
  for (const auto& d : r.right) r.zone.push_back(eye::zone_of(d));
  r.zones = eye::count_per_zone(r.right);
  r.outline = eye::eye_outline(r.right, outline_band_deg);
  r.distances = eye::border_to_outline_distances(r.outline, species.lateral, species.frontal);
  const eye::Coverage rc(eye::coverage_cones(r.right)), lc(eye::coverage_cones(r.left));
  r.field = eye::binocular_field(rc, lc, kBandDeg, kProfileStepDeg);
  r.density = eye::density_map(r.right, kDensityBinDeg, kDensityBinDeg, -90.0);
  r.density_bands = eye::density_by_elevation(r.right, rc, kBandDeg);
  r.spacing_deg = median_spacing_deg(r.right);
  return r;
}

// The model eye of one border method: generated, measured, and its border
// curves sampled every 0.1 degrees of elevation for the plots.
EyeReport measure_model(const std::string& name, const eye::Species& species, const session::EyeOptions& options) {
  // Errors of the border fit concern the table: name its file.
  const std::string species_label = session::eye_source_label(options, true);
  const auto method = eye::parse_border_method(name);
  // The borders are built once (the fitted one runs a Ceres fit) and drive
  // both the zone routine and the plotted curve.
  std::unique_ptr<eye::BorderFunction> lat, fro;
  eye::Eye e;
  try {
    lat = eye::make_border(species.lateral, method, species.lateral_outside_deg);
    fro = eye::make_border(species.frontal, method, species.frontal_outside_deg);
    e = eye::generate_eye(species, *lat, *fro, session::routine_options(options));
  } catch (const InputError& err) {
    if (!err.file().empty()) throw;
    throw InputError(species_label, err.line(), err.field(), err.reason());
  }
  std::vector<eye::Direction> right;
  for (const auto& p : e.ommatidia) right.push_back({p.azimuth_deg, p.elevation_deg});
  EyeReport r = measure_eye(name, right, eye::mirror_directions(right, -270.0), 0.0, species);
  for (int i = 0; i <= 1800; ++i) {
    const double el = -90.0 + 0.1 * i;
    r.curve_e.push_back(el);
    r.curve_lateral.push_back(lat->azimuth_deg(el));
    r.curve_frontal.push_back(fro->azimuth_deg(el));
  }
  return r;
}

// The real eye's records aligned to `reference` (soft ICP, docs/validation.md
// "Alignment"), the objectives over a pitch scan, and the aligned eye measured.
std::unique_ptr<RealEye> measure_real(const std::vector<eye::EyeFileOmmatidium>& records, const std::string& file,
                                      const EyeReport& reference, const eye::Species& species) {
  auto real = std::make_unique<RealEye>();
  real->file = file;
  real->reference_border = reference.name;
  real->aligned = eye::align_eye_file(records, reference.right, file);
  std::vector<double> pitches;  // a uniform scan (shows the hard-ICP ripples honestly)
  for (int k = -30; k <= 30; ++k) pitches.push_back(real->aligned.pitch_deg + k);
  real->profile = eye::alignment_profile(records, reference.right, file, pitches);
  real->report = measure_eye(fs::path(file).filename().string(), real->aligned.right_eye, real->aligned.left_eye,
                             kRealOutlineBandDeg, species);
  return real;
}

// ---- Formatting ----

// x with `digits` decimals (printf's %.<digits>f); "–" for NaN and infinities.
std::string decimals(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream s;
  s.setf(std::ios::fixed, std::ios::floatfield);
  s.precision(digits);
  s << x;
  return s.str();
}

// x with `digits` significant digits (printf's %.<digits>g); "–" for NaN and infinities.
std::string significant(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// JSON number; NaN / infinity become null (JSON has no such numbers).
json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json solid_json(const eye::SolidAngleSr& s) {
  return {{"value", num(s.value)}, {"lower", num(s.lower)}, {"upper", num(s.upper)},
          {"error_bound", num(s.error_bound())}};
}

json widths_json(const eye::LatitudeWidths& w) {
  return {{"elevation_deg", w.elevation_deg},       {"right_deg", num(w.right_deg)},
          {"left_deg", num(w.left_deg)},             {"both_deg", num(w.union_deg)},
          {"overlap_frontal_deg", num(w.overlap_frontal_deg)}, {"overlap_caudal_deg", num(w.overlap_caudal_deg)},
          {"blind_frontal_deg", num(w.blind_frontal_deg)},     {"blind_caudal_deg", num(w.blind_caudal_deg)}};
}

json side_json(const eye::SideDistances& s) {
  json pts = json::array();
  for (std::size_t i = 0; i < s.points.size(); ++i)
    pts.push_back({{"elevation_deg", s.points[i].elevation_deg},
                   {"azimuth_deg", s.points[i].azimuth_deg},
                   {"distance_deg", num(s.distance_deg[i])}});
  return {{"rms_deg", num(s.rms_deg)}, {"max_deg", num(s.max_deg)}, {"points", pts}};
}

json directions_json(const std::vector<eye::Direction>& d) {
  json a = json::array(), e = json::array();
  for (const auto& x : d) {
    a.push_back(x.azimuth_deg);
    e.push_back(x.elevation_deg);
  }
  return {{"azimuth_deg", a}, {"elevation_deg", e}};
}

// The widths at the centre of elevation band k.
const eye::LatitudeWidths& band_centre_widths(const EyeReport& r, std::size_t k) {
  const auto& b = r.field.bands[k];
  const double centre = 0.5 * (b.elevation_min_deg + b.elevation_max_deg);
  return r.field.profile[static_cast<std::size_t>(std::lround((centre + 90.0) / kProfileStepDeg))];
}

json report_json(const EyeReport& r) {
  json bands = json::array();
  for (std::size_t k = 0; k < r.field.bands.size(); ++k) {
    const auto& b = r.field.bands[k];
    const auto& w = band_centre_widths(r, k);
    const auto& d = r.density_bands[k];
    bands.push_back({{"elevation_min_deg", b.elevation_min_deg},
                     {"elevation_max_deg", b.elevation_max_deg},
                     {"right_sr", num(b.right_sr)},
                     {"both_sr", num(b.union_sr)},
                     {"overlap_sr", num(b.overlap_sr)},
                     {"blind_sr", num(b.blind_sr)},
                     {"overlap_frontal_deg_at_centre", num(w.overlap_frontal_deg)},
                     {"blind_caudal_deg_at_centre", num(w.blind_caudal_deg)},
                     {"ommatidia", d.count},
                     {"fov_sr", num(d.fov_sr)},
                     {"ommatidia_per_fov_sr", num(d.per_fov_sr)}});
  }
  json profile = json::array();
  for (const auto& w : r.field.profile) profile.push_back(widths_json(w));
  const int na = static_cast<int>(std::lround(360.0 / kDensityBinDeg)), ne = static_cast<int>(std::lround(180.0 / kDensityBinDeg));
  json per_sr = json::array(), counts = json::array();
  for (int ie = 0; ie < ne; ++ie) {
    json row = json::array(), crow = json::array();
    for (int ia = 0; ia < na; ++ia) {
      const auto& b = r.density[static_cast<std::size_t>(ie * na + ia)];
      row.push_back(num(b.per_sr));
      crow.push_back(b.count);
    }
    per_sr.push_back(row);
    counts.push_back(crow);
  }
  return {{"name", r.name},
          {"ommatidia", r.right.size()},
          {"ommatidia_left", r.left.size()},
          {"zones", {r.zones[0], r.zones[1], r.zones[2], r.zones[3]}},
          {"median_spacing_deg", num(r.spacing_deg)},
          {"outline",
           {{"band_width_deg", r.outline.band_width_deg},
            {"lateral", side_json(r.distances.lateral)},
            {"frontal", side_json(r.distances.frontal)}}},
          {"fov",
           {{"right_sr", solid_json(r.field.right_sr)},
            {"left_sr", solid_json(r.field.left_sr)},
            {"both_sr", solid_json(r.field.union_sr)},
            {"overlap_sr", solid_json(r.field.overlap_sr)},
            {"blind_sr", solid_json(r.field.blind_sr)}}},
          {"equator", widths_json(r.field.equator)},
          {"elevation_bands", bands},
          {"elevation_profile", profile},
          {"density_map",
           {{"bin_deg", kDensityBinDeg}, {"azimuth_min_deg", -90.0}, {"elevation_min_deg", -90.0},
            {"ommatidia_per_sr", per_sr}, {"count", counts}}}};
}

// validation.json's "against": the real eye's report, its alignment and the pitch scan.
json real_json(const RealEye& real) {
  const auto& a = real.aligned;
  json aj = report_json(real.report);
  aj["file"] = real.file;
  aj["reference_border"] = real.reference_border;
  aj["alignment"] = {{"pitch_deg", num(a.pitch_deg)},
                     {"pitch_standard_error_deg", num(a.pitch_standard_error_deg)},
                     {"pitch_curvature_per_rad2", num(a.pitch_curvature_per_rad2)},
                     {"rotation_vector_3dof_deg",
                      {num(a.rotation_vector_3dof_deg[0]), num(a.rotation_vector_3dof_deg[1]),
                       num(a.rotation_vector_3dof_deg[2])}},
                     {"yaw_roll_3dof_deg", num(a.yaw_roll_3dof_deg)},
                     {"rms_mismatch_deg", num(a.rms_mismatch_deg)},
                     {"median_mismatch_deg", num(a.median_mismatch_deg)},
                     {"mirror_asymmetry_deg", num(a.mirror_asymmetry_deg)},
                     {"objective", num(a.objective)},
                     {"final_sigma_deg", num(a.final_sigma_deg)},
                     {"iterations", a.iterations},
                     {"outer_iterations", a.outer_iterations},
                     {"converged", a.converged},
                     {"iterations_3dof", a.iterations_3dof},
                     {"converged_3dof", a.converged_3dof}};
  const auto& profile = real.profile;
  json pp = json::array(), soft = json::array(), hard = json::array();
  for (std::size_t k = 0; k < profile.pitch_deg.size(); ++k) {
    pp.push_back(num(profile.pitch_deg[k]));
    soft.push_back(num(profile.soft_objective[k]));
    hard.push_back(num(profile.hard_icp_cauchy_deg2[k]));
  }
  aj["alignment_profile"] = {{"pitch_deg", pp}, {"soft_objective", soft}, {"hard_icp_cauchy_deg2", hard}};
  return aj;
}

// validation.json.
json validation_json_of(const Validation& v) {
  json j;
  j["species"] = v.species;
  j["profile"] = v.profile;
  j["zone3_factor"] = v.zone3_factor;
  j["definitions"] = {
      {"fov", "union of cones around the ommatidial axes, half-angle 0.75 x median angle to the 6 nearest "
              "neighbours; solid angles integrated on 0.05-degree latitude bands, [lower, upper] a rigorous "
              "bracket"},
      {"outline", "per row (model eyes) or 2-degree elevation band (real eyes) the ommatidium of largest "
                  "(lateral) and smallest (frontal) azimuth, joined by great-circle arcs; distances are "
                  "great-circle degrees from each border-table point to the outline side of the same name"},
      {"zones", "1: a>=0,e>=0; 2: a>=0,e<0; 3: a<0,e<0; 4: a<0,e>=0 (right eye, model frame)"},
      {"widths", "degrees of azimuth on a latitude circle; frontal half = azimuth in [-90, 90), caudal = [90, 270)"},
      {"density", "ommatidia per steradian: 10 x 10-degree bins (bin solid angle (pi/180) da (sin e2 - sin e1)) and "
                  "per steradian of the eye's own FOV in 10-degree elevation bands"}};
  j["methods"] = json::array();
  for (const auto& r : v.models) {
    json mj = report_json(r);
    mj["border"] = r.name;
    j["methods"].push_back(mj);
  }
  if (v.real) j["against"] = real_json(*v.real);
  return j;
}

// One eye's data the plot script needs beyond validation.json.
json plot_eye_json(const EyeReport& r) {
  json j = {{"name", r.name},
            {"right", directions_json(r.right)},
            {"left", directions_json(r.left)},
            {"zone", r.zone},
            {"outline_lateral", directions_json(r.outline.lateral)},
            {"outline_frontal", directions_json(r.outline.frontal)}};
  if (!r.curve_e.empty())
    j["border_curve"] = {{"elevation_deg", r.curve_e}, {"lateral_deg", r.curve_lateral}, {"frontal_deg", r.curve_frontal}};
  return j;
}

// plot_data.json: the plot script's input beside validation.json.
json plot_json_of(const Validation& v, const eye::Species& species) {
  json pj;
  pj["title"] = v.species + ", " + v.profile + " profile";
  pj["models"] = json::array();
  for (const auto& r : v.models) pj["models"].push_back(plot_eye_json(r));
  pj["border_points"] = {{"lateral", json::array()}, {"frontal", json::array()}};
  pj["border_label"] = v.border_label;
  for (const auto& p : species.lateral.points) pj["border_points"]["lateral"].push_back({p.elevation_deg, p.azimuth_deg});
  for (const auto& p : species.frontal.points) pj["border_points"]["frontal"].push_back({p.elevation_deg, p.azimuth_deg});
  if (v.real) pj["real"] = plot_eye_json(v.real->report);
  return pj;
}

// The plots the script draws.
std::vector<std::string> plot_names(const Validation& v) {
  std::vector<std::string> pngs = {"outline.png", "overlap.png", "density.png"};
  if (v.real) pngs.insert(pngs.end(), {"against.png", "alignment.png"});
  return pngs;
}

// validation.md, its tables one function each.
std::string outline_markdown(const Validation& v) {
  std::ostringstream m;
  m << "## Outline vs the measured border (" << v.border_label << ")\n\n"
       "Great-circle distance from every border-table point to the eye's outline (the outermost ommatidium of "
       "each row: largest azimuth = lateral side, smallest = frontal side).\n\n"
       "| eye | ommatidia | zone 1 | zone 2 | zone 3 | zone 4 | lateral RMS | lateral max | frontal RMS | frontal max | "
       "median spacing |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const EyeReport& r) {
    m << "| " << r.name << " | " << r.right.size() << " | " << r.zones[0] << " | " << r.zones[1] << " | " << r.zones[2]
      << " | " << r.zones[3] << " | " << decimals(r.distances.lateral.rms_deg, 2) << " | "
      << decimals(r.distances.lateral.max_deg, 2) << " | " << decimals(r.distances.frontal.rms_deg, 2) << " | "
      << decimals(r.distances.frontal.max_deg, 2) << " | " << decimals(r.spacing_deg, 2) << " |\n";
  };
  for (const auto& r : v.models) row(r);
  if (v.real) row(v.real->report);
  return m.str();
}

std::string fov_markdown(const Validation& v) {
  std::ostringstream m;
  m << "\n## Field of view\n\n"
       "FOV = union of cones around the ommatidial axes, half-angle 0.75 x the median angle to the 6 nearest "
       "neighbours; integrated on 0.05-degree latitude bands (± = rigorous bound). Widths are degrees of azimuth "
       "on the equator.\n\n"
       "| eye | one eye (sr) | both eyes (sr) | overlap (sr) | blind (sr) | overlap at equator, frontal | "
       "blind at equator, caudal |\n|---|---|---|---|---|---|---|\n";
  auto row = [&](const EyeReport& r) {
    const auto& f = r.field;
    m << "| " << r.name << " | " << decimals(f.right_sr.value, 3) << " ± " << decimals(f.right_sr.error_bound(), 3)
      << " | " << decimals(f.union_sr.value, 3) << " ± " << decimals(f.union_sr.error_bound(), 3) << " | "
      << decimals(f.overlap_sr.value, 3) << " | " << decimals(f.blind_sr.value, 3) << " | "
      << decimals(f.equator.overlap_frontal_deg, 2) << " | " << decimals(f.equator.blind_caudal_deg, 2) << " |\n";
  };
  for (const auto& r : v.models) row(r);
  if (v.real) row(v.real->report);
  return m.str();
}

std::string bands_markdown(const EyeReport& r) {
  std::ostringstream m;
  m << "\n### " << r.name << ": per elevation band\n\n"
       "| elevation | one eye (sr) | overlap (sr) | blind (sr) | overlap width at centre | blind width at centre | "
       "ommatidia | ommatidia per sr of FOV |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < r.field.bands.size(); ++k) {
    const auto& b = r.field.bands[k];
    const auto& w = band_centre_widths(r, k);
    const auto& d = r.density_bands[k];
    m << "| " << decimals(b.elevation_min_deg, 0) << " … " << decimals(b.elevation_max_deg, 0) << " | "
      << decimals(b.right_sr, 3) << " | " << decimals(b.overlap_sr, 3) << " | " << decimals(b.blind_sr, 3) << " | "
      << decimals(w.overlap_frontal_deg + w.overlap_caudal_deg, 1) << " | "
      << decimals(w.blind_frontal_deg + w.blind_caudal_deg, 1) << " | " << d.count << " | "
      << (d.fov_sr > 0 ? decimals(d.per_fov_sr, 0) : std::string("–")) << " |\n";
  }
  return m.str();
}

std::string alignment_markdown(const RealEye& real) {
  const auto& a = real.aligned;
  std::ostringstream m;
  m << "\n## Against " << real.report.name << "\n\n"
    << "The real eye is rotated about the x axis (pitch) onto the " << real.reference_border
    << " model eye (soft ICP, docs/validation.md \"Alignment\").\n\n"
    << "| quantity | value |\n|---|---|\n"
    << "| pitch (rotation about +x applied to the file) | " << decimals(a.pitch_deg, 3) << "° |\n"
    << "| pitch standard error (Laplace) | " << decimals(a.pitch_standard_error_deg, 2) << "° |\n"
    << "| 3-DOF check (rotation vector) | (" << decimals(a.rotation_vector_3dof_deg[0], 3) << ", "
    << decimals(a.rotation_vector_3dof_deg[1], 4) << ", " << decimals(a.rotation_vector_3dof_deg[2], 4)
    << ")°, yaw/roll " << decimals(a.yaw_roll_3dof_deg, 4) << "° |\n"
    << "| residual to the nearest model ommatidium, RMS / median | " << decimals(a.rms_mismatch_deg, 3) << "° / "
    << decimals(a.median_mismatch_deg, 3) << "° |\n"
    << "| mirror asymmetry of the file | " << significant(a.mirror_asymmetry_deg, 2) << "° |\n"
    << "| solver | " << a.iterations << " iterations, " << a.outer_iterations << " re-matchings, "
    << (a.converged ? "converged" : "NOT converged") << "; 3-DOF " << a.iterations_3dof << " iterations, "
    << (a.converged_3dof ? "converged" : "NOT converged") << " |\n"
    << "| ommatidia (right / left) | " << real.report.right.size() << " / " << real.report.left.size() << " |\n";
  return m.str();
}

std::string markdown_of(const Validation& v, const std::vector<std::string>& pngs) {
  std::ostringstream m;
  m << "# Eye validation: " << v.species << "\n\n";
  m << "Written by `beeview eye validate` (" << v.profile
    << " profile). Definitions: docs/validation.md in the beeview sources. Angles in degrees, solid angles in "
       "steradians; a model's left eye is the mirror image of its right eye.\n\n";
  m << outline_markdown(v) << fov_markdown(v);
  for (const auto& r : v.models) m << bands_markdown(r);
  if (v.real) m << bands_markdown(v.real->report) << alignment_markdown(*v.real);
  if (!pngs.empty()) {
    m << "\n## Plots\n\n";
    for (const auto& p : pngs) m << "![" << p << "](" << p << ")\n\n";
  }
  return m.str();
}

// ---- Writing ----

// Writes every (name, source path or content) into dir atomically as a set:
// temporaries first, renamed only when all are written; on failure the
// temporaries (and a folder this run created) are removed.
struct OutputFile {
  std::string name;
  std::string content;   // used if source is empty
  std::string source;    // a file to copy
};

void commit_outputs(const std::string& dir, const std::vector<OutputFile>& files, bool created_dir,
                    const std::vector<std::string>& stale) {
  std::vector<beeview::OutputFile> out;
  for (const auto& f : files) out.push_back({(fs::path(dir) / f.name).string(), f.content, f.source});
  try {
    write_files_atomic(out);
  } catch (...) {
    std::error_code ec;
    if (created_dir) fs::remove(dir, ec);  // only if still empty
    throw;
  }
  std::error_code ec;
  for (const auto& s : stale) fs::remove(fs::path(dir) / s, ec);
}

// ---- Reporting ----

// Progress on standard error, with the seconds since the command started.
class Progress {
 public:
  // "beeview: <what> ... (<seconds> s)"
  void step(const std::string& what) const {
    std::cerr << "beeview: " << what << " ... (" << decimals(seconds(), 1) << " s)\n";
  }
  void wrote(const std::string& dir, std::size_t pngs) const {
    std::cerr << "beeview: wrote " << dir << "/ (validation.md, validation.json, " << pngs << " PNGs) in "
              << decimals(seconds(), 1) << " s\n";
  }

 private:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace

void add_eye_validate(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    std::string against;
    std::string out = "validation";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "validate",
      "Validate the model eye: outline vs the measured border, ommatidia per zone, field of view (one eye, both "
      "eyes, binocular overlap, blind sector), density; with --against, a real .eye eye aligned to the model. "
      "Writes OUTDIR/validation.md, validation.json and PNG plots.");
  add_eye_options(cmd, o->eye, true, /*with_all_borders=*/true);
  cmd->add_option("--against", o->against,
                  "a real eye in the .eye format (both eyes, e.g. data/eyes/AM_60185-real.eye): aligned to the "
                  "model eye of the first border method and measured the same way");
  cmd->add_option("-o,--out", o->out, "output folder (created if missing; the report files in it are replaced)")
      ->check(output_folder())
      ->capture_default_str();

  cmd->callback([o]() {
    const Progress progress;
    if (fs::exists(o->out) && !fs::is_directory(o->out))
      throw InputError(o->out, 0, "--out", "exists and is not a folder");
    const eye::Species species = session::load_species(o->eye);
    // The real eye is read first: bad input fails before any work.
    std::vector<eye::EyeFileOmmatidium> records;
    if (!o->against.empty()) records = eye::load_eye_file(o->against);
    std::vector<std::string> methods;
    if (o->eye.border == "all") methods = {"linear", "fritsch-carlson", "fitted"};
    else methods = {o->eye.border};

    Validation v;
    v.species = species.name;
    v.profile = o->eye.profile;
    v.zone3_factor = o->eye.zone3_factor.value_or(o->eye.profile == "thesis" ? "thesis" : "continuous");
    v.border_label = session::border_points_label(o->eye);
    for (const auto& name : methods) {
      progress.step("validating the " + name + " border");
      v.models.push_back(measure_model(name, species, o->eye));
    }
    if (!o->against.empty()) {
      progress.step("aligning " + o->against + " to the " + methods.front() + " model eye");
      v.real = measure_real(records, o->against, v.models.front(), species);
    }

    // The plots are drawn in a temporary folder first: all outputs or none.
    const std::vector<std::string> pngs = plot_names(v);
    const std::string validation_json = validation_json_of(v).dump(1) + "\n";
    TemporaryDirectory tmp;
    write_file_atomic(tmp.path() + "/validation.json", validation_json);
    write_file_atomic(tmp.path() + "/plot_data.json", plot_json_of(v, species).dump() + "\n");
    progress.step("plotting");
    run_python_script(kPlotValidateScript, tmp.path(), {tmp.path(), tmp.path()});

    std::vector<OutputFile> files = {{"validation.md", markdown_of(v, pngs), ""},
                                     {"validation.json", validation_json, ""}};
    for (const auto& p : pngs) {
      const std::string src = tmp.path() + "/" + p;
      if (!fs::exists(src)) throw std::runtime_error("the plotting script did not write " + p);
      files.push_back({p, "", src});
    }
    bool created = false;
    if (!fs::exists(o->out)) created = fs::create_directories(o->out);
    std::vector<std::string> stale;
    if (!v.real) stale = {"against.png", "alignment.png"};
    commit_outputs(o->out, files, created, stale);
    progress.wrote(o->out, pngs.size());
  });
}

}  // namespace beeview::app
