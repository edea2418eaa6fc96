// beeview eye plot: a PNG of the eye in equirectangular azimuth/elevation, with
// the measured border points and the interpolated border (thesis Ill. 4.3/4.4).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/border.h"
#include "cli_common.h"
#include "subprocess.h"

namespace beeview::app {

extern const char* const kPlotEyeScript;

void add_eye_plot(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    DefaultOutput out{"eye.png"};
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "plot", "Plot the eye (1200x650 PNG): ommatidia by zone, border points, interpolated border.");
  add_eye_options(cmd, o->eye, true);
  add_default_output(cmd, o->out, "output PNG");
  cmd->callback([o]() {
    o->out.check();
    const eye::Species s = session::load_species(o->eye);
    const auto method = session::border_method(o->eye);
    const eye::Eye result = session::generate(o->eye, s);

    TemporaryDirectory dir;
    char buf[160];
    std::string omm = "azimuth,elevation,zone\n";
    for (const auto& p : result.ommatidia) {
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%d\n", p.azimuth_deg, p.elevation_deg, p.zone);
      omm += buf;
    }
    write_file_atomic(dir.path() + "/ommatidia.csv", omm);

    std::string pts = "side,elevation,azimuth\n";
    for (const auto& p : s.lateral.points) {
      std::snprintf(buf, sizeof buf, "lateral,%.17g,%.17g\n", p.elevation_deg, p.azimuth_deg);
      pts += buf;
    }
    for (const auto& p : s.frontal.points) {
      std::snprintf(buf, sizeof buf, "frontal,%.17g,%.17g\n", p.elevation_deg, p.azimuth_deg);
      pts += buf;
    }
    write_file_atomic(dir.path() + "/border_points.csv", pts);

    auto lateral = eye::make_border(s.lateral, method, s.lateral_outside_deg);
    auto frontal = eye::make_border(s.frontal, method, s.frontal_outside_deg);
    std::string curve = "elevation,lateral,frontal\n";
    for (int i = 0; i <= 1800; ++i) {
      const double e = -90.0 + 0.1 * i;
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", e, lateral->azimuth_deg(e),
                    frontal->azimuth_deg(e));
      curve += buf;
    }
    write_file_atomic(dir.path() + "/border_curve.csv", curve);

    const std::string title = s.name + ", " + o->eye.border + " border, " + o->eye.profile + " profile";
    write_via_temporary(o->out.path, [&](const std::string& tmp) {
      run_python_script(kPlotEyeScript, dir.path(), {dir.path(), tmp, title, session::border_points_label(o->eye)});
    });
    std::cerr << "beeview: wrote " << o->out.path << " (" << result.ommatidia.size() << " ommatidia, "
              << session::zone_summary(result) << ")\n";
  });
}

}  // namespace beeview::app
