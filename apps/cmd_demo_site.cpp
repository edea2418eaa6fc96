// beeview demo-site: write a synthetic field site as GeoTIFFs (a DEM and an
// orthophoto in a projected CRS), the test data of the terrain benchmarks.
#include <iostream>

#include "beeview/core/input_error.h"
#include "beeview/terrain/crs.h"
#include "beeview/terrain/demo_site.h"
#include "cli_common.h"

namespace beeview::app {

void add_demo_site(CLI::App& app) {
  auto o = std::make_shared<terrain::DemoSiteOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "demo-site",
      "Write a synthetic field site as GeoTIFFs: DIR/dem.tif (Float32 heights of rolling hills) and DIR/ortho.tif "
      "(RGB fields, hedges and tracks), e.g. the 5 km site of docs/field-sites.md with --dem-size 5000.");
  cmd->add_option("--out", *out, "output folder (created if missing)")->check(output_folder())->required();
  cmd->add_option("--dem-size", o->dem_posts, "DEM posts per side")->check(int_in(16, 30000))->capture_default_str();
  cmd->add_option("--post-m", o->post_m, "DEM post spacing in metres")
      ->check(number_in(0, 1000, true))
      ->capture_default_str();
  cmd->add_option("--ortho-per-post", o->ortho_per_post, "orthophoto pixels per DEM post (per side)")
      ->check(int_in(1, 20))
      ->capture_default_str();
  cmd->add_option("--crs", o->crs, "the rasters' CRS (a projected CRS in metres)")
      ->check(
          [](const std::string& v) {
            try {
              const terrain::Crs crs = terrain::Crs::from_user_input(v, "", "--crs");
              if (crs.is_geographic()) return "must be a projected CRS in metres, not the geographic " + crs.name();
            } catch (const InputError& e) {
              return e.reason();
            }
            return std::string();
          },
          "CRS")
      ->capture_default_str();
  cmd->callback([o, out]() {
    const terrain::DemoSite site =
        terrain::write_demo_site(*out, *o, [](const std::string& line) { std::cerr << "beeview: " << line << "\n"; });
    std::cerr << "beeview: wrote " << site.dem << " and " << site.ortho << "\n";
  });
}

}  // namespace beeview::app
