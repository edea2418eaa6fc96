// beeview: the command line. Parses options, calls the libraries, reports.
#include <malloc.h>

#include <functional>
#include <iostream>
#include <string>

#include "beeview/input_error.h"
#include "cli_common.h"

namespace {
// Every FLOAT option of every command must be finite: NaN or infinity given on
// the command line is an error naming the option, raised while parsing, before
// any work (one rule here instead of a check per option).
void require_finite_floats(CLI::App& cmd) {
  static const CLI::Validator finite(
      [](std::string& v) {
        try {
          beeview::parse_number(v, "", 0, "");
          return std::string();
        } catch (const beeview::InputError&) {
          return std::string("must be a finite number, got '") + v + "'";
        }
      },
      "", "FINITE");
  // The type name is "FLOAT", or "FLOAT:..." once an option has described validators.
  for (CLI::Option* opt : cmd.get_options())
    if (opt->get_type_name().rfind("FLOAT", 0) == 0) opt->check(finite);
  for (CLI::App* sub : cmd.get_subcommands([](CLI::App*) { return true; })) require_finite_floats(*sub);
}
}  // namespace

int main(int argc, char** argv) {
  // Loading a large scene grows many big vectors; letting the heap grow in
  // 256 MiB steps (instead of fresh mmaps per allocation) avoids most of the
  // page faults and makes a 1M-triangle OBJ load ~1.5x faster here.
  mallopt(M_TOP_PAD, 256 << 20);
  CLI::App app{"beeview: see through an insect's compound eyes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "beeview 0.1.0");

  CLI::App* eye = app.add_subcommand("eye", "Compound-eye model: generate, tabulate, plot, export, fit, validate");
  eye->require_subcommand(1);
  beeview::app::add_eye_generate(*eye);
  beeview::app::add_eye_border(*eye);
  beeview::app::add_eye_plot(*eye);
  beeview::app::add_eye_export(*eye);
  beeview::app::add_eye_fit_border(*eye);
  beeview::app::add_eye_validate(*eye);
  beeview::app::add_eye_fit_species(*eye);
  beeview::app::add_demo_scene(app);
  beeview::app::add_render(app);
  beeview::app::add_bench(app);
  beeview::app::add_flight(app);
  beeview::app::add_season(app);
  require_finite_floats(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every bad option or value exits 2 like bad input files.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const beeview::InputError& e) {
    std::cerr << "beeview: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "beeview: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
