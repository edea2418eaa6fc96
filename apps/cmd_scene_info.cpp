// beeview scene info: what a scene holds (meshes, triangles, textures, the
// georeference; for a DEM its CRS, extent, posts and the orthophoto).
#include <cstdio>
#include <filesystem>

#include "beeview/render/gltf.h"
#include "beeview/render/scene.h"
#include "beeview/session/view_setup.h"
#include "beeview/terrain/terrain.h"
#include "cli_common.h"

namespace beeview::app {

namespace {

void print_raster(const char* what, const terrain::RasterSummary& r) {
  std::printf("%-13s %s\n", what, r.path.c_str());
  std::printf("  size        %d x %d pixels, %d band%s (%s)\n", r.width, r.height, r.bands, r.bands == 1 ? "" : "s",
              r.data_type.c_str());
  std::printf("  CRS         %s%s%s\n", r.crs_name.c_str(), r.crs_code.empty() ? "" : ", ", r.crs_code.c_str());
  if (!r.vertical_crs.empty()) std::printf("  vertical    %s\n", r.vertical_crs.c_str());
  std::printf("  pixel       %.6g x %.6g CRS units%s\n", r.pixel_size_x, r.pixel_size_y, r.rotated ? " (rotated grid)" : "");
  std::printf("  extent      x %.10g .. %.10g, y %.10g .. %.10g\n", r.min_x, r.max_x, r.min_y, r.max_y);
  if (r.nodata) std::printf("  nodata      %.10g\n", *r.nodata);
}

}  // namespace

void add_scene_info(CLI::App& app) {
  CLI::App* scene = app.add_subcommand("scene", "Inspect scenes.");
  scene->require_subcommand(1);
  struct Opts {
    std::string file;
    std::optional<std::string> ortho;
    std::string axes = "y-up";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = scene->add_subcommand(
      "info",
      "Print what a scene holds: an OBJ's or glTF's meshes, triangles, textures and their sizes, bounds and "
      "georeference, and a glTF's cameras and eyes; a DEM raster's CRS, extent and posts (with --ortho, the "
      "orthophoto's too).");
  cmd->add_option("file", o->file, "the scene: a Wavefront OBJ, PLY or glTF 2.0 file (.gltf, .glb), or a DEM raster GDAL reads")
      ->check(CLI::ExistingFile)
      ->required();
  cmd->add_option("--ortho", o->ortho, "with a DEM: the orthophoto to drape on it")->check(CLI::ExistingFile);
  cmd->add_option("--axes", o->axes, "axis convention of an OBJ file")
      ->check(CLI::IsMember({"y-up", "z-up", "left-handed"}))
      ->capture_default_str();
  cmd->callback([o]() {
    std::string ext = std::filesystem::path(o->file).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".obj" || ext == ".ply" || render::is_gltf_path(o->file)) {
      if (o->ortho) throw CLI::ValidationError("--ortho", "drapes an orthophoto on a DEM, not on a mesh scene");
      session::ViewOptions v;
      v.scene = o->file;
      v.axes = o->axes;
      const session::LoadedScene ls = session::load_scene(v, stderr_messages());
      const render::Scene& s = *ls.scene;
      std::printf("scene         %s (%s, read in %.2f s)\n", o->file.c_str(), ls.gltf ? "glTF 2.0" : ext == ".ply" ? "PLY" : "Wavefront OBJ",
                  ls.load_s);
      std::printf("triangles     %zu (%zu vertices)\n", s.triangle_count(), s.vertex_count());
      std::printf("materials     %zu\n", s.materials().size());
      for (const auto& m : s.materials())
        std::printf("  %-20s %s\n", m.name.c_str(),
                    m.texture >= 0 ? ("texture " + std::to_string(m.texture)).c_str() : "diffuse colour");
      std::printf("textures      %zu (%.1f MiB in memory)\n", s.textures().size(), s.texture_bytes() / 1048576.0);
      for (std::size_t k = 0; k < s.textures().size(); ++k)
        std::printf("  %zu: %d x %d texels\n", k, s.textures()[k].width(), s.textures()[k].height());
      const Eigen::Vector3d lo = s.bounds_min(), hi = s.bounds_max();
      std::printf("bounds        x %.6g .. %.6g, y %.6g .. %.6g, z %.6g .. %.6g m\n", lo.x(), hi.x(), lo.y(), hi.y(),
                  lo.z(), hi.z());
      if (ls.gltf) {
        std::printf("cameras       %zu\n", ls.gltf_cameras.size());
        for (const auto& c : ls.gltf_cameras) {
          const Eigen::Vector3d f = -c.rotation.col(2);
          std::printf("  %-20s at %.6g,%.6g,%.6g looking %.4f,%.4f,%.4f: ", c.name.empty() ? "(unnamed)" : c.name.c_str(),
                      c.position_m.x(), c.position_m.y(), c.position_m.z(), f.x(), f.y(), f.z());
          if (c.compound_eye)
            std::printf("compound eye %s%s%s\n", c.compound_structure.c_str(),
                        c.compound_projection.empty() ? "" : ", projection ", c.compound_projection.c_str());
          else if (c.panoramic)
            std::printf("panoramic\n");
          else if (c.perspective)
            std::printf("perspective, yfov %.4g deg%s\n", c.yfov_rad * 180 / 3.14159265358979323846,
                        c.aspect_ratio ? (", aspect " + std::to_string(*c.aspect_ratio)).c_str() : "");
          else
            std::printf("orthographic (not supported)\n");
        }
        if (ls.skydome) std::printf("background    the scene's background shader (simple_sky)\n");
      }
      if (ls.georef) {
        const auto& g = ls.georef->origin();
        std::printf("georeference  origin lat %.7f, lon %.7f, h %.2f m%s\n", g.lat_deg, g.lon_deg, g.height_m,
                    ls.georef->radar() ? "; radar position given" : "");
      } else {
        std::printf("georeference  none (no %s)\n", session::georeference_sidecar(v).c_str());
      }
      return;
    }
    // As render's --dem (session::check_view_options): the axes of a DEM's scene are fixed.
    if (o->axes != "y-up")
      throw CLI::ValidationError("--axes", "has no effect with a DEM (the terrain is in ENU: x east, y up, z south)");
    terrain::TerrainOptions t;
    t.dem = o->file;
    t.ortho = o->ortho;
    const terrain::TerrainInfo info = terrain::inspect_terrain(t);
    print_raster("DEM", info.dem);
    const double posts = static_cast<double>(info.dem.width) * info.dem.height;
    std::printf("  terrain     up to %.0f triangles (2 per cell; nodata cells are holes)\n",
                2.0 * (info.dem.width - 1) * (info.dem.height - 1));
    std::printf("  memory      about %.0f MiB for the posts\n", posts * 12 / 1048576.0);
    if (info.ortho) {
      print_raster("orthophoto", *info.ortho);
      std::printf("  memory      %.0f MiB as a texture\n",
                  4.0 * (info.ortho->width + 2) * (info.ortho->height + 2) / 1048576.0);
    }
    std::printf("scene frame   ENU at the DEM centre (x east, y up, z south): lat %.7f, lon %.7f, h %.2f m\n",
                info.origin.lat_deg, info.origin.lon_deg, info.origin.height_m);
    std::printf("heights       %s\n", info.heights.c_str());
  });
}

}  // namespace beeview::app
