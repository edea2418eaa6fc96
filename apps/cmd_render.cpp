// beeview render: what a bee (or a pinhole / panoramic camera) sees.
#include <filesystem>
#include <iostream>
#include <optional>

#include "beeview/core/atomic_file.h"
#include "beeview/core/input_error.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "beeview/session/gltf_view.h"
#include "beeview/session/pose.h"
#include "beeview/session/view_setup.h"
#include "beeview/session/receptors.h"
#include "cli_common.h"
#include "view_options_cli.h"

namespace beeview::app {

namespace {
// "x.npy" -> true, "x.csv" -> false; anything else is an error naming --agent.
bool agent_is_npy(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".npy") return true;
  if (ext == ".csv") return false;
  throw CLI::ValidationError("--agent", "must end in .csv or .npy, got '" + path + "'");
}
}  // namespace

void add_render(CLI::App& app) {
  struct Opts {
    session::ViewOptions view;
    std::string camera = "bee";
    int ommatidium_px = 4;
    int width = 0, height = 0;
    double hfov = 0, vfov = 0;
    std::vector<double> background{session::kDefaultBackground.r, session::kDefaultBackground.g, session::kDefaultBackground.b};
    CLI::Option* background_opt = nullptr;
    std::string out, agent;
    std::string channels = "rgb";
    bool force = false;
    CLI::Option *width_opt = nullptr, *height_opt = nullptr, *hfov_opt = nullptr, *vfov_opt = nullptr;
    CLI::App* cmd = nullptr;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a view. Without arguments: the bee view of the demo terrain from 5 m above the ground, to bee-view.png.");
  o->cmd = cmd;
  ViewOptionSet set;
  set.gltf_camera = true;
  set.receptors = true;
  set.sun_time = true;
  add_view_options(cmd, o->view, set);
  const render::PinholeCamera pin0;
  const render::PanoramicCamera pano0;
  char help[200];
  cmd->add_option("--camera", o->camera, "camera (with --gltf-camera: the file's camera's kind)")->check(CLI::IsMember({"bee", "pinhole", "panoramic"}))->capture_default_str();
  cmd->add_option("--ommatidium-px", o->ommatidium_px, "pixels per ommatidium in the bee image")
      ->check(int_in(1, 64))
      ->capture_default_str();
  std::snprintf(help, sizeof help, "image width, pixels (pinhole default %d, panoramic %d)", pin0.width, pano0.width);
  o->width_opt = cmd->add_option("--width", o->width, help)->check(int_in(1, 100000));
  std::snprintf(help, sizeof help, "image height, pixels (pinhole; default %d; panoramic: from the fields of view)", pin0.height);
  o->height_opt = cmd->add_option("--height", o->height, help)->check(int_in(1, 100000));
  std::snprintf(help, sizeof help, "horizontal field of view, degrees (pinhole: from --vfov; panoramic default %g)",
                pano0.hfov_deg);
  o->hfov_opt = cmd->add_option("--hfov", o->hfov, help)->check(number_in(0, 360, true));
  std::snprintf(help, sizeof help, "vertical field of view, degrees (pinhole default %g, panoramic %g)", pin0.vfov_deg,
                pano0.vfov_deg);
  o->vfov_opt = cmd->add_option("--vfov", o->vfov, help)->check(number_in(0, 180, true));
  o->background_opt = cmd->add_option("--background", o->background,
                                      "colour of rays that hit nothing r,g,b in [0,1] (with a skydome: none)")
      ->delimiter(',')
      ->expected(3)
      ->check(number_in(0, 1))
      ->capture_default_str();
  CLI::Option* out = cmd->add_option("-o,--out", o->out, "output image (default bee-view.png; an existing default is kept unless --force)")
                         ->check(output_file());
  cmd->add_option("--agent", o->agent, "also write per-ommatidium colours and world-frame viewing directions: .csv or .npy (bee camera)")->check(output_file());
  cmd->add_option("--channels", o->channels,
                  "rgb, or receptors: the species' photoreceptor signals (bee camera; docs/receptors.md): -o .exr/.tif "
                  "writes the adapted catches as floats, .png the excitations in false colour (UV blue, blue green, green red); "
                  "--agent gains q_*, e_*, hex_x, hex_y")
      ->check(CLI::IsMember({"rgb", "receptors"}))
      ->capture_default_str();
  cmd->add_flag("--force", o->force, "allow replacing the default output file bee-view.png (-o FILE is always replaced)")
      ->excludes(out);
  cmd->callback([o]() {
    std::string out = o->out;
    if (out.empty()) {
      out = "bee-view.png";
      if (std::filesystem::exists(out) && !o->force)
        throw CLI::ValidationError("--out", "default output '" + out + "' exists; pass -o FILE or --force");
    }
    // With --gltf-camera the file says which camera it is (docs/gltf.md).
    const bool gltf_camera = o->view.gltf_camera.has_value();
    if (gltf_camera) {
      for (const char* name : {"--camera", "--hfov", "--vfov"})
        if (o->cmd->get_option(name)->count() > 0)
          throw CLI::ValidationError(name, "--gltf-camera's file gives the camera and its field of view; give " +
                                               std::string(name) + " or --gltf-camera, not both");
    }
    // Options of one camera are errors with another, never silently ignored.
    static const char* const kBeeOnly[] = {"--ommatidium-px", "--agent", "--eye", "--eye-file", "--eye-scale-m-per-mm",
                                           "--acceptance-rule", "--acceptance-deg", "--eye-layout", "--species",
                                           "--border", "--border-table", "--profile", "--zone3-factor", "--eye-offset",
                                           "--quality", "--samples", "--sampler", "--channels"};
    o->view.receptors = o->channels == "receptors";
    if (o->camera != "bee")
      for (const char* name : kBeeOnly)
        if (o->cmd->get_option(name)->count() > 0)
          throw CLI::ValidationError(name, "applies to the bee camera only (--camera bee), not --camera " + o->camera);
    if (o->camera == "bee" && !gltf_camera)
      for (CLI::Option* opt : {o->width_opt, o->height_opt, o->hfov_opt, o->vfov_opt})
        if (opt->count() > 0)
          throw CLI::ValidationError(opt->get_name(), "applies to --camera pinhole or panoramic, not the bee camera");
    if (o->camera != "bee" && o->view.texture_filter == "filtered")
      throw CLI::ValidationError("--texture-filter", "filtered lookups follow the bee's acceptance cones: --camera bee "
                                                     "only (pinhole and panoramic: bilinear or nearest)");
    if (o->camera == "panoramic" && o->height_opt->count() > 0)
      throw CLI::ValidationError("--height", "applies to --camera pinhole; a panorama's height follows from --width, "
                                             "--hfov and --vfov");
    if (o->camera == "pinhole" && o->hfov_opt->count() > 0 && o->vfov_opt->count() > 0)
      throw CLI::ValidationError("--hfov", "give --hfov or --vfov for a pinhole camera, not both (the other follows "
                                           "from the aspect ratio)");
    const bool npy_agent = !o->agent.empty() && agent_is_npy(o->agent);
    render::check_image_path(out);
    const bool float_out = o->view.receptors && render::is_float_image_path(out);
    const Eigen::Vector3d bg = session::vec3(o->background, "--background");
    // Check everything that can be checked before the (slow) scene load.
    render::PinholeCamera pin;
    render::PanoramicCamera pano;
    try {
      if (o->camera == "pinhole") {
        if (*o->width_opt) pin.width = o->width;
        if (*o->height_opt) pin.height = o->height;
        if (*o->hfov_opt) pin.hfov_deg = o->hfov;
        if (*o->vfov_opt) pin.vfov_deg = o->vfov;
        pin.validate();
      } else if (o->camera == "panoramic") {
        if (*o->width_opt) pano.width = o->width;
        if (*o->hfov_opt) pano.hfov_deg = o->hfov;
        if (*o->vfov_opt) pano.vfov_deg = o->vfov;
        pano.validate();
      }
    } catch (const InputError& e) {
      throw CLI::ValidationError("--" + e.field(), e.reason());
    }
    const std::unique_ptr<geo::GeoReference> georef = session::load_georeference(o->view);
    session::check_view_options(o->view, georef.get());
    const render::Sampler sampler = session::make_sampler(o->view);
    std::optional<render::CompoundEye> eye;
    if (!gltf_camera) eye.emplace(session::make_eye(o->view, stderr_messages()));

    // Receptors: the species' curves, the illuminant, the spectra file, before the scene is read.
    std::optional<session::ReceptorInputs> receptor_inputs;
    if (o->view.receptors) {
      receptor_inputs = session::load_receptor_inputs(o->view, session::spectra_sidecar(o->view));
      if (receptor_inputs->receptors.size() != 3)
        throw CLI::ValidationError("--channels", "a receptor image needs 3 receptors; " +
                                                     receptor_inputs->species_label + " has " +
                                                     std::to_string(receptor_inputs->receptors.size()) +
                                                     " (Python's render_agent gives any number)");
    }
    const session::LoadedScene scene = session::load_scene(o->view, stderr_messages());
    std::cerr << "beeview: loaded " << scene.path << " (" << scene.scene->triangle_count() << " triangles, "
              << scene.load_s << " s)\n";
    for (const std::string& w : scene.scene->warnings()) std::cerr << "beeview: warning: " << w << "\n";
    for (const std::string& n : scene.notes) std::cerr << "beeview: note: " << n << "\n";
    if (receptor_inputs && scene.scene->filter() == render::TextureFilter::Filtered)
      throw CLI::ValidationError("--channels", "receptor signals are not computed with the filtered texture lookup "
                                               "that " + scene.effects_source + " declares yet: add --texture-filter bilinear");
    std::vector<std::string> notes;
    render::Pose pose;
    std::string camera = o->camera;
    if (gltf_camera) {
      session::GltfView view = session::make_gltf_view(o->view, scene, *o->width_opt ? o->width : 0,
                                                       *o->height_opt ? o->height : 0, stderr_messages());
      camera = session::to_string(view.kind);
      // The checks above, now that the file has said which camera it is.
      if (camera != "bee")
        for (const char* name : kBeeOnly)
          if (o->cmd->get_option(name)->count() > 0)
            throw CLI::ValidationError(name, "applies to a bee camera; --gltf-camera '" + *o->view.gltf_camera +
                                                 "' is a " + camera + " camera");
      if (camera == "bee")
        for (CLI::Option* opt : {o->width_opt, o->height_opt})
          if (opt->count() > 0)
            throw CLI::ValidationError(opt->get_name(), "applies to pinhole and panoramic cameras; --gltf-camera '" +
                                                            *o->view.gltf_camera + "' is a compound eye");
      if (camera != "bee" && o->view.texture_filter == "filtered")
        throw CLI::ValidationError("--texture-filter", "filtered lookups follow the bee's acceptance cones: a bee "
                                                       "camera only");
      pose = view.pose;
      pin = view.pinhole;
      pano = view.panoramic;
      if (view.eye) eye = std::move(view.eye);
      notes = view.notes;
    } else {
      pose = session::make_pose(o->view, *scene.scene, scene.georef.get(), &notes);
    }
    if (o->background_opt->count() && scene.skydome && scene.effects.skydome)
      notes.push_back("--background is not seen: the skydome takes every ray that misses the scene (--no-skydome "
                      "shows the background)");
    for (const std::string& n : notes) std::cerr << "beeview: note: " << n << "\n";
    render::Renderer renderer(*scene.scene);
    session::configure_renderer(renderer, scene);
    renderer.set_background({static_cast<float>(bg.x()), static_cast<float>(bg.y()), static_cast<float>(bg.z())});

    render::Image image;
    std::string agent;
    if (camera == "pinhole") {
      image = renderer.render(pin, pose);
    } else if (camera == "panoramic") {
      image = renderer.render(pano, pose);
    } else if (receptor_inputs) {
      const session::ReceptorSetup setup = session::make_receptor_setup(*receptor_inputs, *scene.scene);
      std::cerr << "beeview: " << session::describe(setup) << "\n";
      const session::ReceptorSignals sig = session::render_receptors(renderer, setup, *eye, sampler, pose);
      // The image: adapted catches q in the species' order (floats), or the
      // excitations E = q / (q + 1) in false colour after UV photography:
      // shortest-wave receptor blue, middle green, longest red (a white
      // reflector is mid-grey, E = 0.5; nothing saturates).
      const std::vector<int>& ord = setup.inputs.hexagon_order;
      std::vector<render::Rgb> shown(eye->size());
      for (std::size_t k = 0; k < shown.size(); ++k) {
        const auto& q = sig.q[k];
        const auto& e = sig.e[k];
        shown[k] = float_out ? render::Rgb{float(q[0]), float(q[1]), float(q[2])}
                             : render::Rgb{float(e[ord[2]]), float(e[ord[1]]), float(e[ord[0]])};
      }
      image = eye->paint(shown, o->ommatidium_px);
      if (!o->agent.empty()) {
        const auto colours = renderer.render(*eye, sampler, pose);  // the agent file keeps its r, g, b
        const render::AgentColumns extra = session::receptor_agent_columns(sig);
        agent = npy_agent ? render::agent_npy(*eye, colours, pose, extra) : render::agent_csv(*eye, colours, pose, extra);
      }
    } else {
      const auto colours = renderer.render(*eye, sampler, pose);
      image = eye->paint(colours, o->ommatidium_px);
      if (!o->agent.empty())
        agent = npy_agent ? render::agent_npy(*eye, colours, pose) : render::agent_csv(*eye, colours, pose);
    }
    if (float_out)
      render::write_float_image(image, out, receptor_inputs ? session::receptor_names(*receptor_inputs)
                                                           : std::vector<std::string>{"R", "G", "B"});
    else
      render::write_image(image, out);
    if (!o->agent.empty()) {
      try {
        write_file_atomic(o->agent, agent);
      } catch (...) {
        std::filesystem::remove(out);  // all outputs or none
        throw;
      }
      std::cerr << "beeview: wrote " << o->agent << " (" << eye->size() << " ommatidia)\n";
    }
    std::cerr << "beeview: wrote " << out << " (" << image.width() << "x" << image.height() << ", " << camera
              << " camera at " << session::describe_pose(o->view, pose, scene.georef.get());
    if (camera == "bee")
      std::cerr << ", " << eye->size() << " ommatidia x " << sampler.sample_count() << " " << render::to_string(sampler.kind()) << " samples";
    std::cerr << ")\n";
  });
}

}  // namespace beeview::app
