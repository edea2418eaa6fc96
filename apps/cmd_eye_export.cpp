// beeview eye export: the eye in another format (.eye, CompoundRay's).
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/eye_file.h"
#include "cli_common.h"

namespace beeview::app {

void add_eye_export(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    std::string format = "eye", eye_csv;
    DefaultOutput out{"eye.eye"};
    double radius_mm = 1.0, focal_offset_mm = 0.27, separation_mm = 2.6, acceptance_deg = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "export", "Write both eyes as a .eye file (CompoundRay's format; beeview's camera frame, millimetres).");
  add_eye_options(cmd, o->eye, true);
  cmd->add_option("--format", o->format, "output format")->check(CLI::IsMember({"eye"}))->capture_default_str();
  CLI::Option* eye_csv = cmd->add_option("--eye", o->eye_csv, "ommatidia CSV of the right eye (default: generated from the species)")
                             ->check(CLI::ExistingFile);
  for (const char* zone_option : {"--border", "--border-table", "--profile", "--zone3-factor"})
    cmd->get_option(zone_option)->excludes(eye_csv);  // they describe the eye --eye replaces
  cmd->add_option("--eye-radius-mm", o->radius_mm, "radius of the sphere the lenses sit on")
      ->check(number_in(0, 1000, true))
      ->capture_default_str();
  cmd->add_option("--focal-offset-mm", o->focal_offset_mm, "distance behind the lens where rays start")
      ->check(number_in(0, 1000))
      ->capture_default_str();
  cmd->add_option("--eye-separation-mm", o->separation_mm, "distance between the two eye centres")
      ->check(number_in(0, 1000))
      ->capture_default_str();
  cmd->add_option("--acceptance-deg", o->acceptance_deg, "acceptance angle, degrees (default: the species')")
      ->check(number_in(0, 180, true, true));
  add_default_output(cmd, o->out, "output file");
  cmd->callback([o]() {
    o->out.check();
    const eye::Species species = session::load_species(o->eye);
    std::vector<eye::Direction> dirs;
    if (!o->eye_csv.empty()) {
      dirs = eye::load_ommatidia_csv(o->eye_csv);
    } else {
      for (const auto& om : session::generate(o->eye, species).ommatidia) dirs.push_back({om.azimuth_deg, om.elevation_deg});
    }
    const double acceptance = o->acceptance_deg > 0 ? o->acceptance_deg : species.acceptance_deg;
    const auto records = eye::eye_file_from_directions(dirs, acceptance, o->radius_mm, o->focal_offset_mm, o->separation_mm);
    write_file_atomic(o->out.path, eye::format_eye_file(records));
    std::cerr << "beeview: wrote " << o->out.path << " (" << records.size() << " ommatidia, both eyes)\n";
  });
}

}  // namespace beeview::app
