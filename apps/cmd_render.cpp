// beeview render: what a bee (or a pinhole / panoramic camera) sees.
#include <filesystem>
#include <iostream>

#include "beeview/atomic_file.h"
#include "beeview/render/image.h"
#include "beeview/render/renderer.h"
#include "view_setup.h"

namespace beeview::app {

void add_render(CLI::App& app) {
  struct Opts {
    ViewOptions view;
    std::string camera = "bee";
    int ommatidium_px = 4;
    int width = 0, height = 0;
    double hfov = 0, vfov = 0;
    std::vector<double> background{0.62, 0.76, 0.94};
    std::string out, agent;
    bool force = false;
    CLI::Option *width_opt = nullptr, *height_opt = nullptr, *hfov_opt = nullptr, *vfov_opt = nullptr;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a view. Without arguments: the bee view of the demo terrain from 5 m above the ground, to bee-view.png.");
  add_view_options(cmd, o->view);
  cmd->add_option("--camera", o->camera, "camera")->check(CLI::IsMember({"bee", "pinhole", "panoramic"}))->capture_default_str();
  cmd->add_option("--ommatidium-px", o->ommatidium_px, "pixels per ommatidium in the bee image")->capture_default_str();
  o->width_opt = cmd->add_option("--width", o->width, "image width (pinhole default 500, panoramic 1000)");
  o->height_opt = cmd->add_option("--height", o->height, "image height (pinhole; default 400)");
  o->hfov_opt = cmd->add_option("--hfov", o->hfov, "horizontal field of view, degrees (panoramic default 360)");
  o->vfov_opt = cmd->add_option("--vfov", o->vfov, "vertical field of view, degrees (pinhole default 50, panoramic 180)");
  cmd->add_option("--background", o->background, "colour of rays that hit nothing r,g,b in [0,1]")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  cmd->add_option("-o,--out", o->out, "output image (default bee-view.png; an existing default is kept unless --force)");
  cmd->add_option("--agent", o->agent, "also write per-ommatidium colours: .csv or .npy (bee camera)");
  cmd->add_flag("--force", o->force, "allow replacing the default output file");
  cmd->callback([o]() {
    std::string out = o->out;
    if (out.empty()) {
      out = "bee-view.png";
      if (std::filesystem::exists(out) && !o->force)
        throw CLI::ValidationError("--out", "default output '" + out + "' exists; pass -o FILE or --force");
    }
    if (!o->agent.empty() && o->camera != "bee")
      throw CLI::ValidationError("--agent", "agent output needs --camera bee");
    render::check_image_path(out);
    const Eigen::Vector3d bg = vec3(o->background, "--background");
    if (bg.minCoeff() < 0 || bg.maxCoeff() > 1)
      throw CLI::ValidationError("--background", "components must be in [0, 1]");
    // Check everything that can be checked before the (slow) scene load.
    render::PinholeCamera pin;
    render::PanoramicCamera pano;
    if (o->camera == "pinhole") {
      if (*o->width_opt) pin.width = o->width;
      if (*o->height_opt) pin.height = o->height;
      if (*o->hfov_opt) pin.hfov_deg = o->hfov;
      if (*o->vfov_opt) pin.vfov_deg = o->vfov;
      if (*o->hfov_opt && !(o->hfov > 0)) throw CLI::ValidationError("--hfov", "must be in (0, 180) degrees");
      pin.validate();
    } else if (o->camera == "panoramic") {
      if (*o->width_opt) pano.width = o->width;
      if (*o->hfov_opt) pano.hfov_deg = o->hfov;
      if (*o->vfov_opt) pano.vfov_deg = o->vfov;
      pano.validate();
    } else if (o->ommatidium_px < 1 || o->ommatidium_px > 64) {
      throw CLI::ValidationError("--ommatidium-px", "must be in [1, 64]");
    }
    const render::Sampler sampler = make_sampler(o->view);
    const render::CompoundEye eye = make_eye(o->view);

    const LoadedScene scene = load_scene(o->view);
    std::cerr << "beeview: loaded " << scene.path << " (" << scene.scene->triangle_count() << " triangles, "
              << scene.load_s << " s)\n";
    const render::Pose pose = make_pose(o->view, *scene.scene, scene.georef.get());
    render::Renderer renderer(*scene.scene);
    renderer.set_background({static_cast<float>(bg.x()), static_cast<float>(bg.y()), static_cast<float>(bg.z())});
    configure_renderer(renderer, scene);

    render::Image image;
    std::string agent;
    const bool npy_agent = o->agent.size() >= 4 && o->agent.compare(o->agent.size() - 4, 4, ".npy") == 0;
    if (o->camera == "pinhole") {
      image = renderer.render(pin, pose);
    } else if (o->camera == "panoramic") {
      image = renderer.render(pano, pose);
    } else {
      const auto colours = renderer.render(eye, sampler, pose);
      image = eye.paint(colours, o->ommatidium_px);
      if (!o->agent.empty()) agent = npy_agent ? render::agent_npy(eye, colours) : render::agent_csv(eye, colours);
    }
    render::write_image(image, out);
    if (!o->agent.empty()) {
      try {
        write_file_atomic(o->agent, agent);
      } catch (...) {
        std::filesystem::remove(out);  // all outputs or none
        throw;
      }
      std::cerr << "beeview: wrote " << o->agent << " (" << eye.size() << " ommatidia)\n";
    }
    const auto& p = pose.position();
    std::cerr << "beeview: wrote " << out << " (" << image.width() << "x" << image.height() << ", " << o->camera
              << " camera at " << p.x() << "," << p.y() << "," << p.z();
    if (o->camera == "bee")
      std::cerr << ", " << eye.size() << " ommatidia x " << sampler.sample_count() << " " << render::to_string(sampler.kind()) << " samples";
    std::cerr << ")\n";
  });
}

}  // namespace beeview::app
