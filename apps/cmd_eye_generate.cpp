// beeview eye generate: run the zone routine and write the ommatidia CSV.
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/ommatidia_csv.h"
#include "cli_common.h"

namespace beeview::app {

void add_eye_generate(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    std::string out;
    bool force = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "generate",
      "Generate the ommatidia of one (right) eye: CSV 'azimuth,elevation' in degrees, no "
      "header, 17 significant digits, generation order.");
  add_eye_options(cmd, o->eye, true);
  cmd->add_option("-o,--out", o->out,
                  "output CSV (default: ommatidia-<profile>-<border>.csv in the current folder; "
                  "an existing default file is never overwritten without --force)")
      ->check(output_file());
  cmd->add_flag("--force", o->force, "allow overwriting the default output file (-o FILE is always replaced)")
      ->excludes("--out");
  cmd->callback([o]() {
    std::string out = o->out;
    if (out.empty()) {
      out = "ommatidia-" + o->eye.profile + "-" + o->eye.border + ".csv";
      if (std::filesystem::exists(out) && !o->force)
        throw CLI::ValidationError("--out", "default output '" + out +
                                                "' exists; pass -o FILE or --force to replace it");
    }
    const eye::Species species = session::load_species(o->eye);
    const eye::Eye result =
        session::generate(o->eye, species);
    write_file_atomic(out, eye::format_ommatidia_csv(result.ommatidia));
    std::cerr << "beeview: wrote " << result.ommatidia.size() << " ommatidia (" << session::zone_summary(result)
              << ") of " << species.name << ", " << o->eye.profile << " profile, " << o->eye.border
              << " border, to " << out << "\n";
  });
}

}  // namespace beeview::app
