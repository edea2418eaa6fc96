// beeview eye border: tabulate the interpolated border functions.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/eyemodel/border.h"
#include "cli_common.h"

namespace beeview::app {

void add_eye_border(CLI::App& eye_cmd) {
  struct Opts {
    session::EyeOptions eye;
    double from = -90, to = 90, step = 1;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = eye_cmd.add_subcommand(
      "border", "Tabulate the border functions: CSV 'elevation,lateral,frontal' (degrees).");
  add_eye_options(cmd, o->eye, false);
  cmd->add_option("--from", o->from, "first elevation (degrees)")->check(number_in(-90, 90))->required();
  cmd->add_option("--to", o->to, "last elevation (degrees, >= --from)")->check(number_in(-90, 90))->required();
  cmd->add_option("--step", o->step, "elevation step (degrees)")->check(number_in(0, 180, true))->required();
  cmd->add_option("-o,--out", o->out, "output CSV (default: standard output)")->check(output_file());
  cmd->callback([o]() {
    if (!std::isfinite(o->from)) throw CLI::ValidationError("--from", "must be a finite number");
    if (!std::isfinite(o->to)) throw CLI::ValidationError("--to", "must be a finite number");
    if (!std::isfinite(o->step) || !(o->step > 0))
      throw CLI::ValidationError("--step", "must be a positive finite number");
    if (o->to < o->from) throw CLI::ValidationError("--to", "must not be below --from");
    const double n_steps = std::floor((o->to - o->from) / o->step + 1e-9);
    if (n_steps > 10'000'000) throw CLI::ValidationError("--step", "more than 10^7 rows requested");

    const eye::Species s = session::load_species(o->eye);
    const auto method = session::border_method(o->eye);
    auto lateral = eye::make_border(s.lateral, method, s.lateral_outside_deg);
    auto frontal = eye::make_border(s.frontal, method, s.frontal_outside_deg);
    std::string csv = "elevation,lateral,frontal\n";
    char buf[128];
    for (long i = 0; i <= static_cast<long>(n_steps); ++i) {
      const double e = o->from + static_cast<double>(i) * o->step;  // no accumulated drift
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", e, lateral->azimuth_deg(e),
                    frontal->azimuth_deg(e));
      csv += buf;
    }
    if (o->out.empty()) {
      std::cout << csv;
    } else {
      write_file_atomic(o->out, csv);
      std::cerr << "beeview: wrote " << (static_cast<long>(n_steps) + 1) << " border rows to " << o->out
                << "\n";
    }
  });
}

}  // namespace beeview::app
