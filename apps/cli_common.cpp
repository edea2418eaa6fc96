#include "cli_common.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "beeview/core/input_error.h"
#include "beeview/session/view_options.h"

namespace beeview::app {

void add_eye_options(CLI::App* cmd, session::EyeOptions& o, bool with_profile, bool with_all_borders, bool with_border) {
  cmd->add_option("--species", o.species_file, "species JSON file (default: built-in honeybee)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--border-table", o.border_table,
                  "border CSV in Seidl's layout (elevation_1_2,azimuth_max_1_2,elevation_3_4,"
                  "azimuth_max_3_4) replacing the species' border")
      ->check(CLI::ExistingFile);
  std::vector<std::string> borders = {"linear", "fritsch-carlson", "fitted"};
  if (with_all_borders) borders.push_back("all");
  if (with_border)
  cmd->add_option("--border", o.border,
                  with_all_borders ? "border: linear, fritsch-carlson, fitted, or all three side by side"
                                   : "border: linear or fritsch-carlson interpolation, or the Ceres fit (see eye fit-border)")
      ->check(CLI::IsMember(borders))
      ->capture_default_str();
  if (with_profile) {
    cmd->add_option("--profile", o.profile,
                    "clean = the model without implementation accidents; thesis = the "
                    "published CSV, artefacts included")
        ->check(CLI::IsMember({"clean", "thesis"}))
        ->capture_default_str();
    cmd->add_option("--zone3-factor", o.zone3_factor,
                    "zone 3 rule for -45<=a<=0, -50<e<=0: continuous = (50-|e|)/50 (clean "
                    "default), thesis = (90-e)/40 (thesis default)")
        ->check(CLI::IsMember({"continuous", "thesis"}));
  }
}

session::MessageSink stderr_messages() {
  return [](const std::string& line) { std::fprintf(stderr, "beeview: %s\n", line.c_str()); };
}

void parse_shard_option(const std::string& text, int& i, int& n) {
  const std::string_view t(text);
  const auto slash = t.find('/');
  auto number = [](std::string_view digits, int& out) {
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), out);
    return !digits.empty() && std::isdigit(static_cast<unsigned char>(digits[0])) && r.ec == std::errc() &&
           r.ptr == digits.data() + digits.size();
  };
  if (slash == std::string_view::npos || !number(t.substr(0, slash), i) || !number(t.substr(slash + 1), n) || n < 1 ||
      n > 1'000'000 || i >= n)
    throw CLI::ValidationError("--shard", "must be i/N with 0 <= i < N <= 1000000, not '" + text + "'");
}

double median(std::vector<double> v) {
  if (v.empty()) throw std::invalid_argument("median of an empty list");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

CLI::Validator int_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& v) {
        long long x = 0;
        const char* b = v.data();
        const char* e = v.data() + v.size();
        if (!v.empty() && *b == '+') ++b;
        const auto r = std::from_chars(b, e, x);
        if (v.empty() || r.ec != std::errc() || r.ptr != e || x < lo || x > hi)
          return (lo == 1 ? "must be a positive integer (at most " + std::to_string(hi) + ")"
                          : "must be an integer in " + range) +
                 ", got '" + v + "'";
        return std::string();
      },
      "INT in " + range, "INT_IN");
}

CLI::Validator number_in(double lo, double hi, bool open_lo, bool open_hi) {
  const std::string range =
      (open_lo ? "(" : "[") + session::format_number(lo) + ", " + session::format_number(hi) + (open_hi ? ")" : "]");
  return CLI::Validator(
      [=](std::string& v) {
        double x = 0;
        try {
          x = parse_number(v, "", 0, "");
        } catch (const InputError&) {
          return "must be a finite number in " + range + ", got '" + v + "'";
        }
        const bool ok = (open_lo ? x > lo : x >= lo) && (open_hi ? x < hi : x <= hi);
        return ok ? std::string() : "must be in " + range + ", got '" + v + "'";
      },
      "FLOAT in " + range, "NUMBER_IN");
}

namespace {
// Whether a file can be created in the existing folder `dir`: by creating
// (and removing) an empty probe file, because access(W_OK) says yes to root on
// read-only mounts and pseudo file systems. Empty: writable; else why not.
std::string folder_not_writable(const std::filesystem::path& dir) {
  const std::filesystem::path probe =
      (dir.empty() ? std::filesystem::path(".") : dir) / (".beeview-write-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(probe.c_str());
  return "";
}
}  // namespace

CLI::Validator output_file() {
  return CLI::Validator(
      [](std::string& v) {
        namespace fs = std::filesystem;
        if (v.empty()) return std::string("must name a file, got ''");
        const fs::path p(v);
        if (fs::is_directory(p)) return "'" + v + "' is a folder; give a file name";
        const fs::path parent = p.parent_path();
        std::error_code ec;
        if (!parent.empty() && !fs::is_directory(parent, ec))
          return "folder '" + parent.string() + "' does not exist (for '" + v + "')";
        if (const std::string why = folder_not_writable(parent); !why.empty())
          return "cannot write into folder '" + (parent.empty() ? std::string(".") : parent.string()) + "' (for '" +
                 v + "'): " + why;
        return std::string();
      },
      "", "OUTPUT_FILE");
}

void add_default_output(CLI::App* cmd, DefaultOutput& o, const std::string& what) {
  o.option = cmd->add_option("-o,--out", o.path, what + " (an existing default is kept unless --force)")
                 ->check(output_file())
                 ->capture_default_str();
  cmd->add_flag("--force", o.force, "allow replacing the default output file (-o FILE is always replaced)")
      ->excludes(o.option);
}

void DefaultOutput::check() const {
  if (option->count() == 0 && std::filesystem::exists(path) && !force)
    throw CLI::ValidationError("--out", "default output '" + path + "' exists; pass -o FILE or --force to replace it");
}

CLI::Validator output_folder() {
  return CLI::Validator(
      [](std::string& v) {
        namespace fs = std::filesystem;
        if (v.empty()) return std::string("must name a folder, got ''");
        std::error_code ec;
        for (fs::path p = fs::path(v); !p.empty(); p = p.parent_path()) {
          if (fs::exists(p, ec)) {
            if (!fs::is_directory(p, ec)) return "'" + p.string() + "' is not a folder (for '" + v + "')";
            const std::string why = folder_not_writable(p);
            return why.empty() ? std::string() : "cannot write into folder '" + p.string() + "' (for '" + v + "'): " + why;
          }
          if (p == p.parent_path()) break;
        }
        // No part of a relative path exists yet: it goes into the working folder.
        if (fs::path(v).is_relative())
          if (const std::string why = folder_not_writable("."); !why.empty())
            return "cannot write into the working folder (for '" + v + "'): " + why;
        return std::string();
      },
      "", "OUTPUT_FOLDER");
}

namespace {
std::vector<OptionRule>& rules() {
  static std::vector<OptionRule> r;
  return r;
}
}  // namespace

std::string command_path(const CLI::App* cmd) {
  std::string path;
  for (const CLI::App* c = cmd; c && c->get_parent(); c = c->get_parent())
    path = c->get_name() + (path.empty() ? "" : " " + path);
  return path;
}

void declare_override(const CLI::App* cmd, const std::string& option, const std::string& other,
                      const std::string& what, bool whole) {
  OptionRule rule{command_path(cmd), option, other, what, whole};
  for (const OptionRule& r : rules())  // the tree may be built more than once (the fuzzer)
    if (r.command == rule.command && r.option == rule.option && r.other == rule.other) return;
  rules().push_back(std::move(rule));
}

const std::vector<OptionRule>& option_rules() { return rules(); }

}  // namespace beeview::app
