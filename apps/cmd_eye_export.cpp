// beeview eye export: the eye in another format (.eye, CompoundRay's).
#include <iostream>

#include "beeview/atomic_file.h"
#include "beeview/eyemodel/eye_file.h"
#include "cli_common.h"

namespace beeview::app {

void add_eye_export(CLI::App& eye_cmd) {
  struct Opts {
    EyeOptions eye;
    std::string format = "eye", eye_csv, out = "eye.eye";
    double radius_mm = 1.0, focal_offset_mm = 0.27, separation_mm = 2.6, acceptance_deg = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "export", "Write both eyes as a .eye file (CompoundRay's format; beeview's camera frame, millimetres).");
  add_eye_options(cmd, o->eye, true);
  cmd->add_option("--format", o->format, "output format")->check(CLI::IsMember({"eye"}))->capture_default_str();
  cmd->add_option("--eye", o->eye_csv, "ommatidia CSV of the right eye (default: generated from the species)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--eye-radius-mm", o->radius_mm, "radius of the sphere the lenses sit on")->capture_default_str();
  cmd->add_option("--focal-offset-mm", o->focal_offset_mm, "distance behind the lens where rays start")
      ->capture_default_str();
  cmd->add_option("--eye-separation-mm", o->separation_mm, "distance between the two eye centres")
      ->capture_default_str();
  cmd->add_option("--acceptance-deg", o->acceptance_deg, "acceptance angle (default: the species')");
  cmd->add_option("-o,--out", o->out, "output file")->capture_default_str();
  cmd->callback([o]() {
    const eye::Species species = load_species(o->eye);
    std::vector<eye::Direction> dirs;
    if (!o->eye_csv.empty()) {
      dirs = eye::load_ommatidia_csv(o->eye_csv);
    } else {
      for (const auto& om : generate(o->eye, species).ommatidia) dirs.push_back({om.azimuth_deg, om.elevation_deg});
    }
    const double acceptance = o->acceptance_deg > 0 ? o->acceptance_deg : species.acceptance_deg;
    const auto records = eye::eye_file_from_directions(dirs, acceptance, o->radius_mm, o->focal_offset_mm, o->separation_mm);
    write_file_atomic(o->out, eye::format_eye_file(records));
    std::cerr << "beeview: wrote " << o->out << " (" << records.size() << " ommatidia, both eyes)\n";
  });
}

}  // namespace beeview::app
