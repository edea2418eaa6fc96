// beeview eye fit-species: fit the zone model (five constants and border) to a
// real eye in .eye format, after aligning it into the eye-model frame.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/eye_alignment.h"
#include "beeview/eyemodel/eye_file.h"
#include "beeview/eyemodel/species_fit.h"
#include "beeview/eyemodel/zone_routine.h"
#include "cli_common.h"

namespace beeview::app {

namespace {

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A fitted constant on the bounds [0.2, 30] deg of the fit: not determined by the eye.
bool at_bound_k(double v) { return v <= 0.2 + 1e-6 || v >= 30.0 - 1e-6; }


}  // namespace

void add_eye_fit_species(CLI::App& eye_cmd) {
  struct Opts {
    std::string against, out = "species.json", report, name, credit;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "fit-species",
      "Fit the zone model's five interommatidial constants and border to a real eye (.eye), after "
      "aligning it to the honeybee model eye; writes a species file usable with --species");
  cmd->add_option("--against", o->against, "the real eye (.eye file, both eyes)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "species JSON to write")->check(output_file())->capture_default_str();
  cmd->add_option("--report", o->report, "Markdown report (default: --out with .md)")->check(output_file());
  cmd->add_option("--name", o->name, "species name (default: from the file name)");
  cmd->add_option("--credit", o->credit, "provenance/credit of the eye data, stored in the species' source");
  cmd->callback([o]() {
    const std::string report =
        !o->report.empty() ? o->report : std::filesystem::path(o->out).replace_extension(".md").string();
    if (std::filesystem::weakly_canonical(report) == std::filesystem::weakly_canonical(o->out))
      throw CLI::ValidationError("--report", "the report and the species file name the same file: " + report);
    // Names and credit go into JSON: refuse invalid UTF-8 before the work.
    try {
      (void)nlohmann::json({o->name, o->credit, o->against}).dump();
    } catch (const nlohmann::json::exception&) {
      throw CLI::ValidationError("--name/--credit/--against", "must be valid UTF-8");
    }
    const auto records = eye::load_eye_file(o->against);
    std::cerr << "beeview: " << records.size() << " ommatidia in " << o->against << "; aligning to the honeybee model eye...\n";
    std::vector<eye::Direction> reference;
    for (const auto& om : eye::generate_eye(eye::honeybee(), eye::BorderMethod::Linear, eye::clean_profile()).ommatidia)
      reference.push_back({om.azimuth_deg, om.elevation_deg});
    const eye::AlignedEye aligned = eye::align_eye_file(records, reference, o->against);
    std::cerr << "beeview: pitch " << fmt(aligned.pitch_deg, 2) << " deg, median mismatch "
              << fmt(aligned.median_mismatch_deg, 2) << " deg; fitting the constants...\n";
    const double acceptance = median(aligned.right_acceptance_deg);
    const std::string stem = std::filesystem::path(o->against).stem().string();
    const std::string name = o->name.empty() ? "fitted to " + stem : o->name;
    std::string source = "Zone model (Stürzl et al. 2010) fitted by `beeview eye fit-species` to the right eye of " +
                         std::filesystem::path(o->against).filename().string() + " (" +
                         std::to_string(aligned.right_eye.size()) + " ommatidia), aligned by a pitch of " +
                         fmt(aligned.pitch_deg, 2) + " deg about x.";
    if (!o->credit.empty()) source += " Eye data: " + o->credit;
    const eye::SpeciesFit fit = eye::fit_species(aligned.right_eye, acceptance, name, source, {}, o->against);
    const eye::Eye regenerated = eye::generate_eye(fit.species, eye::BorderMethod::Linear, eye::clean_profile());

    nlohmann::ordered_json j = nlohmann::ordered_json::parse(eye::species_to_json(fit.species));
    j["fit"] = {{"tool", "beeview eye fit-species"},
                {"against", std::filesystem::path(o->against).filename().string()},
                {"alignment_pitch_deg", aligned.pitch_deg},
                {"alignment_median_mismatch_deg", aligned.median_mismatch_deg},
                {"right_eye_ommatidia", aligned.right_eye.size()},
                {"ommatidia_in_objective", fit.used},
                {"rms_relative_residual", fit.rms_relative_residual},
                {"standard_error_deg", [&] {
                   nlohmann::json a = nlohmann::json::array();
                   const double fv[5] = {fit.fitted.h_min_deg, fit.fitted.h_mid_deg, fit.fitted.h_max_deg,
                                         fit.fitted.v_min_deg, fit.fitted.v_max_deg};
                   for (int k = 0; k < 5; ++k)
                     a.push_back(std::isfinite(fit.standard_error_deg[k]) && !at_bound_k(fv[k])
                                     ? nlohmann::json(fit.standard_error_deg[k])
                                     : nlohmann::json());
                   return a;
                 }()},
                {"ceres_iterations", fit.iterations},
                {"converged", fit.converged},
                {"regenerated_ommatidia", regenerated.ommatidia.size()},
                {"sturzl_2010_honeybee", {{"h_min", 2.4}, {"h_mid", 3.7}, {"h_max", 4.6}, {"v_min", 1.5}, {"v_max", 4.5}}}};
    const auto& g = fit.fitted;
    std::string md = "# Zone model fitted to " + stem + "\n\n" + source + "\n\n";
    md += "| constant | fitted (deg) | standard error (deg) | Stürzl et al. 2010 honeybee (deg) | ratio |\n"
          "|---|---:|---:|---:|---:|\n";
    const double f[5] = {g.h_min_deg, g.h_mid_deg, g.h_max_deg, g.v_min_deg, g.v_max_deg};
    const double ref[5] = {2.4, 3.7, 4.6, 1.5, 4.5};
    const char* names[5] = {"h_min", "h_mid", "h_max", "v_min", "v_max"};
    for (int k = 0; k < 5; ++k)
      md += std::string("| ") + names[k] + " | " + fmt(f[k]) + " | " +
            (at_bound_k(f[k]) ? std::string("at bound") : std::isfinite(fit.standard_error_deg[k]) ? fmt(fit.standard_error_deg[k]) : std::string("undetermined")) + " | " +
            fmt(ref[k], 1) + " | " + fmt(f[k] / ref[k]) + " |\n";
    md += "\nRight eye: " + std::to_string(aligned.right_eye.size()) + " ommatidia, " + std::to_string(fit.used) +
          " with a balanced neighbourhood used in the objective; RMS relative residual " +
          fmt(fit.rms_relative_residual, 4) + "; Ceres " + std::to_string(fit.iterations) + " iterations, " +
          (fit.converged ? "converged" : "NOT converged") + ".\n\n";
    md += "The fitted species regenerates " + std::to_string(regenerated.ommatidia.size()) +
          " ommatidia per eye (" + session::zone_summary(regenerated) + "). Acceptance angle (median of the file): " +
          fmt(acceptance, 3) + " deg. Border: the eye's outline in 5 deg elevation bands (" +
          std::to_string(fit.species.lateral.points.size()) + " lateral, " +
          std::to_string(fit.species.frontal.points.size()) + " frontal points).\n\n";
    bool at_bound = false;
    for (double v : f) at_bound = at_bound || at_bound_k(v);
    if (at_bound)
      md += "**Warning:** constants at the bounds [0.2, 30] deg are not determined by this eye; the species "
            "is provisional (see docs/eyemodel.md, \"Real scans\").\n\n";
    j["fit"]["constants_at_bounds"] = at_bound;
    md += "Method: docs/eyemodel.md, \"Fitting a species to a real eye\".\n";
    write_files_atomic({{o->out, j.dump(2) + "\n", ""}, {report, md, ""}});
    std::cerr << "beeview: fitted h_min " << fmt(g.h_min_deg) << ", h_mid " << fmt(g.h_mid_deg) << ", h_max "
              << fmt(g.h_max_deg) << ", v_min " << fmt(g.v_min_deg) << ", v_max " << fmt(g.v_max_deg)
              << " deg (Stürzl: 2.4/3.7/4.6, 1.5/4.5); regenerated eye " << regenerated.ommatidia.size()
              << " ommatidia\n";
    if (at_bound)
      std::cerr << "beeview: warning: constants at the bounds [0.2, 30] deg are not determined by this eye "
                   "(docs/eyemodel.md, \"Real scans\")\n";
    std::cerr << "beeview: wrote " << o->out << " and " << report << "\n";
  });
}

}  // namespace beeview::app
