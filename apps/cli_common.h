// Shared option groups and helpers of the beeview subcommands.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "beeview/session/eye_options.h"
#include "beeview/session/messages.h"

namespace beeview::app {

// Registers --species, --border-table, --border (and --profile, --zone3-factor
// when with_profile) on cmd; with_all_borders adds "all" to the border names.
// with_border = false leaves --border out (commands that use every border method).
void add_eye_options(CLI::App* cmd, session::EyeOptions& o, bool with_profile, bool with_all_borders = false,
                     bool with_border = true);

// Prints the session library's messages on stderr as "beeview: LINE".
session::MessageSink stderr_messages();

// Registration of the subcommands (one file each).
void add_eye_generate(CLI::App& eye);
void add_eye_border(CLI::App& eye);
void add_eye_plot(CLI::App& eye);
void add_eye_export(CLI::App& eye);
void add_eye_fit_border(CLI::App& eye);
void add_eye_validate(CLI::App& eye);
void add_eye_fit_species(CLI::App& eye);
void add_demo_scene(CLI::App& app);
void add_demo_site(CLI::App& app);
void add_receptors(CLI::App& app);
void add_sun(CLI::App& app);
void add_scene_info(CLI::App& app);
void add_render(CLI::App& app);
void add_bench(CLI::App& app);
void add_bench_accuracy(CLI::App& bench);  // registered by add_bench
void add_bench_effects(CLI::App& bench);   // registered by add_bench
void add_bench_season(CLI::App& bench);    // registered by add_bench
void add_flight(CLI::App& app);
void add_season(CLI::App& app);  // plan, render, verify

// Median of a non-empty list (mean of the two middle values for an even count).
double median(std::vector<double> values);
// --shard "i/N": decimal digits only, 0 <= i < N <= 1000000; else
// CLI::ValidationError("--shard", ...) quoting the text.
void parse_shard_option(const std::string& text, int& i, int& n);
// Monotonic wall-clock time in seconds, for timing work.
double now_s();

// Validators for option values, checked while parsing (before any work).
// Their messages read "--option: must be ..., got 'VALUE'", and their
// descriptions ("INT in [1, 100000]", "FLOAT in (0, 180)") are what
// `--help` and the command tree (`beeview help-tree`, docs/cli.md) show, so
// the option-space test reads the valid range from the binary itself.
// An integer in [lo, hi].
CLI::Validator int_in(long long lo, long long hi);
// A finite number in the interval from lo to hi; open_lo / open_hi exclude
// the end points.
CLI::Validator number_in(double lo, double hi, bool open_lo = false, bool open_hi = false);
// An output file: its folder must exist (the path the user typed is named).
CLI::Validator output_file();
// An output folder (created if missing): it, or its nearest existing
// ancestor, must be a folder.
CLI::Validator output_folder();

// -o/--out with a default file name, and --force: an existing default output
// is never replaced without --force (a file given with -o always is).
struct DefaultOutput {
  std::string path;  // the default; -o replaces it
  bool force = false;
  CLI::Option* option = nullptr;
  // Throws CLI::ValidationError("--out") when the default exists, without -o or --force.
  void check() const;
};
void add_default_output(CLI::App* cmd, DefaultOutput& o, const std::string& what);

// Option rules that CLI11 cannot express (one option replaces what another
// sets): declared next to the options, printed in docs/cli.md and checked
// both ways by the option-space test (tests/cli/option_space.py).
struct OptionRule {
  std::string command;  // "render", "eye generate", ...
  std::string option, other;  // `option` overrides `other`
  std::string what;           // what it replaces, for the docs
  bool whole = true;          // true: `option other` gives what `option` alone gives; false: a part only
};
void declare_override(const CLI::App* cmd, const std::string& option, const std::string& other,
                      const std::string& what, bool whole = true);
const std::vector<OptionRule>& option_rules();
// "render", "eye generate", "bench render": the command's path below the main app.
std::string command_path(const CLI::App* cmd);

}  // namespace beeview::app
