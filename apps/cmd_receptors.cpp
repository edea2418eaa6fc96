// beeview receptors: tabulate a species' photoreceptor curves (docs/receptors.md).
#include <iostream>

#include "beeview/core/atomic_file.h"
#include "beeview/session/view_options.h"
#include "beeview/spectral/receptors.h"
#include "cli_common.h"

namespace beeview::app {

void add_receptors(CLI::App& app) {
  struct Opts {
    session::EyeOptions eye;
    std::string out;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "receptors",
      "Tabulate the species' photoreceptor sensitivities: CSV 'wavelength_nm,<receptor>...' from 300 to 700 nm in 1 nm "
      "steps, each curve normalised to a maximum of 1 (Govardovskii et al. 2000 A1 templates or the species' tables).");
  cmd->add_option("--species", o->eye.species_file, "species JSON with a \"receptors\" list (default: the built-in honeybee)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "output CSV (default: standard output)")->check(output_file());
  cmd->callback([o]() {
    const eye::Species species = session::load_species(o->eye);
    const std::string label = o->eye.species_file.value_or("the built-in honeybee");
    if (species.receptors.empty())
      throw CLI::ValidationError("--species", label + " declares no photoreceptors: add a \"receptors\" list "
                                                      "(data/species/README.md)");
    const std::vector<spectral::Receptor> rec = spectral::make_receptors(species.receptors, label);
    std::vector<std::string> names;
    std::vector<spectral::Spectrum> curves;
    for (const auto& r : rec) names.push_back(r.name), curves.push_back(r.sensitivity);
    const std::string csv = spectral::format_spectra_csv(names, curves);
    if (o->out.empty()) {
      std::cout << csv;
      return;
    }
    write_file_atomic(o->out, csv);
    std::cerr << "beeview: wrote " << o->out << " (" << rec.size() << " receptors of " << label << ", 300-700 nm)\n";
    for (const auto& r : rec)
      std::cerr << "beeview:   " << r.name << ": "
                << (r.lambda_max_nm ? "lambda_max " + session::format_number(*r.lambda_max_nm) + " nm (template)"
                                    : std::string("measured table"))
                << ", peak at " << r.sensitivity.argmax_nm() << " nm\n";
  });
}

}  // namespace beeview::app
