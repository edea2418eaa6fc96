// beeview eye fit-border: fit the smooth border to the species' points with
// Ceres and report residuals and cross-validation errors of every method.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/fitted_border.h"
#include "beeview/core/input_error.h"
#include "cli_common.h"
#include "subprocess.h"

namespace beeview::app {

extern const char* const kPlotBorderScript;

namespace {

// Points whose great-circle residual exceeds this many loss scales are
// flagged: the robust fit has essentially ignored them.
constexpr double kOutlierScales = 3.0;

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

nlohmann::json side_json(const eye::BorderTable& table, const eye::BorderSideFit& f,
                         const eye::BorderFitOptions& o) {
  nlohmann::json points = nlohmann::json::array();
  const eye::FittedBorder border(f, 0.0);
  for (std::size_t i = 0; i < table.points.size(); ++i) {
    points.push_back({{"elevation_deg", table.points[i].elevation_deg},
                      {"azimuth_deg", table.points[i].azimuth_deg},
                      {"fitted_azimuth_deg", border.azimuth_deg(table.points[i].elevation_deg)},
                      {"residual_deg", f.residual_deg[i]},
                      {"residual_arc_deg", f.residual_arc_deg[i]}});
  }
  nlohmann::json per_penalty = nlohmann::json::array();
  for (std::size_t p = 0; p < o.penalty_grid.size(); ++p)
    per_penalty.push_back({{"penalty", o.penalty_grid[p]},
                           {"rms_deg", f.cv_rms_deg_per_penalty[p]},
                           {"rms_arc_deg", f.cv_rms_arc_deg_per_penalty[p]}});
  return {{"penalty", f.penalty},
          {"knots_deg", f.curve.knots()},
          {"coefficients_deg", f.curve.coefficients()},
          {"coefficient_step_signs", f.step_signs},
          {"lower_cap", {f.lower_cap.elevation_deg, f.lower_cap.azimuth_deg}},
          {"upper_cap", {f.upper_cap.elevation_deg, f.upper_cap.azimuth_deg}},
          {"points", points},
          {"rms_deg", f.rms_deg},
          {"max_abs_deg", f.max_abs_deg},
          {"rms_arc_deg", f.rms_arc_deg},
          {"max_abs_arc_deg", f.max_abs_arc_deg},
          {"ceres", {{"iterations", f.iterations}, {"converged", f.converged}, {"final_cost", f.final_cost}}},
          {"cross_validation",
           {{"fitted_rms_deg", f.cv_rms_deg},
            {"fitted_rms_arc_deg", f.cv_rms_arc_deg},
            {"linear_rms_deg", f.cv_linear_rms_deg},
            {"linear_rms_arc_deg", f.cv_linear_rms_arc_deg},
            {"fritsch_carlson_rms_deg", f.cv_fc_rms_deg},
            {"fritsch_carlson_rms_arc_deg", f.cv_fc_rms_arc_deg},
            {"per_penalty", per_penalty}}}};
}

std::string side_markdown(const std::string& name, const eye::BorderTable& table, const eye::BorderSideFit& f,
                          const eye::BorderFitOptions& o) {
  std::string md = "## " + name + " border\n\n";
  md += "Chosen penalty: **" + fmt(f.penalty, 4) + "** (leave-one-out over " +
        std::to_string(table.points.size() >= 4 ? table.points.size() - 4 : 0) +
        " points); Ceres: " + std::to_string(f.iterations) + " iterations, " +
        (f.converged ? "converged" : "NOT converged") + ".\n\n";
  md += "| elevation (deg) | measured azimuth (deg) | fitted (deg) | residual (deg) | great-circle residual (deg) |\n";
  md += "|---:|---:|---:|---:|---:|\n";
  const eye::FittedBorder border(f, 0.0);
  for (std::size_t i = 0; i < table.points.size(); ++i) {
    const double e = table.points[i].elevation_deg;
    md += "| " + fmt(e, 1) + " | " + fmt(table.points[i].azimuth_deg, 1) + " | " + fmt(border.azimuth_deg(e)) +
          " | " + fmt(f.residual_deg[i]) + " | " + fmt(f.residual_arc_deg[i]) +
          (i == 0 || i + 1 == table.points.size() ? " (cap, kept)"
           : std::abs(f.residual_arc_deg[i]) > kOutlierScales * o.loss_scale_deg ? " (**treated as an outlier**)"
                                                                               : "") +
          " |\n";
  }
  md += "\nResiduals: RMS " + fmt(f.rms_deg) + " deg, max " + fmt(f.max_abs_deg) + " deg (great-circle: RMS " +
        fmt(f.rms_arc_deg) + " deg, max " + fmt(f.max_abs_arc_deg) + " deg).\n\n";
  md += "Leave-one-out prediction error (RMS, same points for every method):\n\n";
  md += "| method | azimuth (deg) | great-circle (deg) |\n|---|---:|---:|\n";
  md += "| linear | " + fmt(f.cv_linear_rms_deg) + " | " + fmt(f.cv_linear_rms_arc_deg) + " |\n";
  md += "| Fritsch–Carlson | " + fmt(f.cv_fc_rms_deg) + " | " + fmt(f.cv_fc_rms_arc_deg) + " |\n";
  md += "| fitted (chosen penalty) | " + fmt(f.cv_rms_deg) + " | " + fmt(f.cv_rms_arc_deg) + " |\n\n";
  md += "Per penalty: ";
  for (std::size_t p = 0; p < o.penalty_grid.size(); ++p)
    md += (p ? ", " : "") + fmt(o.penalty_grid[p], 4) + " → " + fmt(f.cv_rms_arc_deg_per_penalty[p]);
  md += " (great-circle RMS, deg).\n\n";
  return md;
}

}  // namespace

void add_eye_fit_border(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    std::string out = "fitted_border.json";
    std::string report;
    std::string table;
    std::string plot;
    double loss_scale_deg = 1.0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "fit-border",
      "Fit the smooth border (--border fitted) to the species' points with Ceres; write it with "
      "residuals and the cross-validation errors of linear, Fritsch-Carlson and fitted");
  add_eye_options(cmd, o->eye, false, false, /*with_border=*/false);  // it fits and compares every method
  cmd->add_option("-o,--out", o->out, "fitted border and report numbers (JSON)")->check(output_file())->capture_default_str();
  cmd->add_option("--report", o->report, "Markdown report (default: --out with .md)")->check(output_file());
  cmd->add_option("--table", o->table,
                  "also tabulate the fitted border every 0.5 deg in Seidl's CSV layout (usable as "
                  "--border-table with --border linear)")
      ->check(output_file());
  cmd->add_option("--plot", o->plot,
                  "also draw linear, Fritsch-Carlson and fitted borders with the points and the "
                  "fitted residuals (PNG, matplotlib)")
      ->check(output_file());
  cmd->add_option("--loss-scale-deg", o->loss_scale_deg, "robust loss scale (great-circle degrees)")
      ->check(number_in(0, 90, true))
      ->capture_default_str();
  cmd->callback([o]() {
    if (!(o->loss_scale_deg > 0) || !std::isfinite(o->loss_scale_deg))
      throw CLI::ValidationError("--loss-scale-deg", "must be a positive number of degrees");
    if (!o->plot.empty() && std::filesystem::path(o->plot).extension() != ".png")
      throw CLI::ValidationError("--plot", "must name a .png file");
    const std::string report =
        !o->report.empty() ? o->report : std::filesystem::path(o->out).replace_extension(".md").string();
    {
      std::vector<std::string> paths = {o->out, report};
      if (!o->table.empty()) paths.push_back(o->table);
      if (!o->plot.empty()) paths.push_back(o->plot);
      for (std::size_t a = 0; a < paths.size(); ++a)
        for (std::size_t b = a + 1; b < paths.size(); ++b)
          if (std::filesystem::weakly_canonical(paths[a]) == std::filesystem::weakly_canonical(paths[b]))
            throw CLI::ValidationError("-o/--report/--table/--plot", "two outputs name the same file: " + paths[a]);
    }
    const eye::Species s = session::load_species(o->eye);
    const std::string label = session::eye_source_label(o->eye, true);
    eye::BorderFitOptions fo;
    fo.loss_scale_deg = o->loss_scale_deg;
    std::cerr << "beeview: fitting the lateral and frontal borders (" << fo.penalty_grid.size()
              << " penalties, leave-one-out)...\n";
    const eye::BorderSideFit lat = eye::fit_border_side_cv(s.lateral, fo, label, "border.lateral");
    const eye::BorderSideFit fro = eye::fit_border_side_cv(s.frontal, fo, label, "border.frontal");

    nlohmann::json j = {
        {"species", s.name},
        {"source", label},
        {"method",
         "clamped cubic B-spline, knots at the table elevations between the two cap points (kept), "
         "coefficient steps sign-constrained by the median-of-3 smoothed data, great-circle residuals "
         "under Huber then Cauchy loss, penalty on the integral of (cos e s'')^2, penalty chosen by "
         "leave-one-out great-circle RMS (docs/eyemodel.md)"},
        {"loss_scale_deg", fo.loss_scale_deg},
        {"penalty_grid", fo.penalty_grid},
        {"lateral", side_json(s.lateral, lat, fo)},
        {"frontal", side_json(s.frontal, fro, fo)}};
    std::string md = "# Fitted eye border: " + s.name + "\n\nSource of the points: " + label +
                     ". Robust loss scale " + fmt(fo.loss_scale_deg, 2) +
                     " deg. Produced by `beeview eye fit-border`; the method is described in docs/eyemodel.md.\n\n";
    md += side_markdown("Lateral (zones 1/2)", s.lateral, lat, fo);
    md += side_markdown("Frontal (zones 3/4)", s.frontal, fro, fo);

    std::string csv;
    if (!o->table.empty()) {
      csv = "elevation_1_2,azimuth_max_1_2,elevation_3_4,azimuth_max_3_4\n";
      const eye::FittedBorder bl(lat, s.lateral_outside_deg), bf(fro, s.frontal_outside_deg);
      auto samples = [](const eye::BorderTable& t) {
        std::vector<double> e;
        const double lo = t.min_elevation_deg(), hi = t.max_elevation_deg();
        const int n = static_cast<int>(std::ceil((hi - lo) / 0.5));
        for (int i = 0; i <= n; ++i) e.push_back(i == n ? hi : lo + (hi - lo) * i / n);
        return e;
      };
      const auto el = samples(s.lateral), ef = samples(s.frontal);
      char buf[160];
      for (std::size_t i = 0; i < std::max(el.size(), ef.size()); ++i) {
        std::string row;
        if (i < el.size()) {
          std::snprintf(buf, sizeof buf, "%.17g,%.17g", el[i], bl.azimuth_deg(el[i]));
          row += buf;
        } else {
          row += ",";
        }
        row += ",";
        if (i < ef.size()) {
          std::snprintf(buf, sizeof buf, "%.17g,%.17g", ef[i], bf.azimuth_deg(ef[i]));
          row += buf;
        } else {
          row += ",";
        }
        csv += row + "\n";
      }
    }
    TemporaryDirectory plot_dir;
    std::string plot_tmp;
    if (!o->plot.empty()) {
      // Drawn first (into a temporary), so a plotting failure leaves no output at all.
      std::string pts = "side,elevation,azimuth,residual\n", curves = "elevation,side,linear,fritsch_carlson,fitted\n";
      char buf[200];
      for (int side = 0; side < 2; ++side) {
        const eye::BorderTable& t = side ? s.frontal : s.lateral;
        const eye::BorderSideFit& f = side ? fro : lat;
        const char* name = side ? "frontal" : "lateral";
        for (std::size_t i = 0; i < t.points.size(); ++i) {
          std::snprintf(buf, sizeof buf, "%s,%.17g,%.17g,%.17g\n", name, t.points[i].elevation_deg,
                        t.points[i].azimuth_deg, f.residual_deg[i]);
          pts += buf;
        }
        const eye::LinearBorder lin(t, 0.0);
        const eye::FritschCarlsonBorder fc(t, 0.0);
        const eye::FittedBorder fit(f, 0.0);
        const double lo = t.min_elevation_deg(), hi = t.max_elevation_deg();
        for (int k = 0; k <= 1000; ++k) {
          const double e = k == 1000 ? hi : lo + (hi - lo) * k / 1000.0;
          std::snprintf(buf, sizeof buf, "%.17g,%s,%.17g,%.17g,%.17g\n", e, name, lin.azimuth_deg(e),
                        fc.azimuth_deg(e), fit.azimuth_deg(e));
          curves += buf;
        }
      }
      write_file_atomic(plot_dir.path() + "/points.csv", pts);
      write_file_atomic(plot_dir.path() + "/curves.csv", curves);
      plot_tmp = plot_dir.path() + "/border.png";
      run_python_script(kPlotBorderScript, plot_dir.path(),
                        {plot_dir.path(), plot_tmp, "Eye border of " + s.name + ": linear, Fritsch-Carlson, fitted",
                         session::border_points_label(o->eye)});
    }
    std::vector<OutputFile> outputs = {{o->out, j.dump(2) + "\n", ""}, {report, md, ""}};
    if (!o->table.empty()) outputs.push_back({o->table, csv, ""});
    if (!plot_tmp.empty()) outputs.push_back({o->plot, "", plot_tmp});
    write_files_atomic(outputs);
    std::cerr << "beeview: lateral: penalty " << lat.penalty << ", residual RMS " << fmt(lat.rms_deg) << " deg, max "
              << fmt(lat.max_abs_deg) << " deg; leave-one-out RMS (great-circle deg) linear "
              << fmt(lat.cv_linear_rms_arc_deg) << ", Fritsch-Carlson " << fmt(lat.cv_fc_rms_arc_deg) << ", fitted "
              << fmt(lat.cv_rms_arc_deg) << "\n";
    std::cerr << "beeview: frontal: penalty " << fro.penalty << ", residual RMS " << fmt(fro.rms_deg) << " deg, max "
              << fmt(fro.max_abs_deg) << " deg; leave-one-out RMS (great-circle deg) linear "
              << fmt(fro.cv_linear_rms_arc_deg) << ", Fritsch-Carlson " << fmt(fro.cv_fc_rms_arc_deg) << ", fitted "
              << fmt(fro.cv_rms_arc_deg) << "\n";
    for (int side = 0; side < 2; ++side) {
      const eye::BorderTable& t = side ? s.frontal : s.lateral;
      const eye::BorderSideFit& f = side ? fro : lat;
      for (std::size_t i = 1; i + 1 < t.points.size(); ++i)
        if (std::abs(f.residual_arc_deg[i]) > kOutlierScales * fo.loss_scale_deg)
          std::cerr << "beeview: warning: " << (side ? "frontal" : "lateral") << " point at elevation "
                    << t.points[i].elevation_deg << " deg is " << fmt(f.residual_arc_deg[i], 2)
                    << " deg (great circle) off the fitted border: treated as an outlier\n";
    }
    std::cerr << "beeview: wrote " << o->out << " and " << report << (o->table.empty() ? "" : " and " + o->table)
              << (o->plot.empty() ? "" : " and " + o->plot) << "\n";
  });
}

}  // namespace beeview::app
