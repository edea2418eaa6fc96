#include "cli_app.h"

#include <iostream>

#include "beeview/core/input_error.h"
#include "cli_common.h"
#include "cli_tree.h"

namespace beeview::app {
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

// `beeview help-tree`: the command tree for the option-space test, the
// command-line fuzzer and docs/cli.md. Hidden from --help (group "").
void add_help_tree(CLI::App& app) {
  auto format = std::make_shared<std::string>("json");
  CLI::App* cmd = app.add_subcommand("help-tree", "Print the command tree (JSON or Markdown)")->group("");
  cmd->add_option("--format", *format, "json or markdown")->check(CLI::IsMember({"json", "markdown"}))->capture_default_str();
  const CLI::App* root = &app;
  cmd->callback([format, root]() {
    std::cout << (*format == "json" ? command_tree_json(*root) : command_tree_markdown(*root));
  });
}
}  // namespace

namespace {
void build_tree(CLI::App& app) {
  app.require_subcommand(1);
  app.set_version_flag("--version", "beeview 0.1.0");

  CLI::App* eye = app.add_subcommand("eye", "Compound-eye model: generate, tabulate, plot, export, fit, validate");
  eye->require_subcommand(1);
  add_eye_generate(*eye);
  add_eye_border(*eye);
  add_eye_plot(*eye);
  add_eye_export(*eye);
  add_eye_fit_border(*eye);
  add_eye_validate(*eye);
  add_eye_fit_species(*eye);
  add_demo_scene(app);
  add_demo_site(app);
  add_scene_info(app);
  add_receptors(app);
  add_sun(app);
  add_render(app);
  add_bench(app);
  add_flight(app);
  add_season(app);
  add_help_tree(app);
  require_finite_floats(app);
}
}  // namespace

std::string cli_tree_json() {
  CLI::App app{"beeview: see through an insect's compound eyes", "beeview"};
  build_tree(app);
  return command_tree_json(app);
}

int run_cli(const std::vector<std::string>& args) {
  CLI::App app{"beeview: see through an insect's compound eyes", "beeview"};
  build_tree(app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  if (!reversed.empty()) reversed.pop_back();  // the program name
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every bad option or value exits 2 like bad input files.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const OptionError& e) {
    // A value the session library refused: said as CLI11 says its own option errors.
    app.exit(CLI::ValidationError(e.field(), e.reason()));
    return 2;
  } catch (const InputError& e) {
    std::cerr << "beeview: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "beeview: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace beeview::app
