// `haystack picture`: a PNG picture of a scene (front and side views, objects coloured by their
// role), from the scene as loaded, before any step; see tools/render/scene_picture.h.

#include <iostream>
#include <string>

#include "framework/error.h"
#include "tools/haystack/commands.h"
#include "tools/render/scene_picture.h"

namespace haystack::tools {

namespace {

struct PictureCommand : Command {
  std::string scene_file;
  std::string out;
  int width = render::kPictureWidth;
  int height = render::kPictureHeight;

  int run() override {
    try {
      render::writeScenePicture(scene_file, out, width, height, *factory, [](const Diagnostic& d) {
        if (d.severity != Severity::kInfo) std::cerr << d.format() << "\n";
      });
    } catch (const render::PngError& e) {
      std::cerr << "haystack picture: error: " << e.what() << "\n";
      return 1;
    } catch (const InputError& e) {
      std::cerr << e.what();
      if (std::string(e.what()).back() != '\n') std::cerr << "\n";
      std::cerr << "haystack picture: the scene could not be loaded\n";
      return 1;
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addPictureCommand(CLI::App& app) {
  auto command = std::make_unique<PictureCommand>();
  auto* sub = app.add_subcommand(
      "picture",
      "Draw a scene as loaded (no step) into a PNG: front and side views, skin and liver "
      "translucent, vessels, ribs, tumour, needle and its path, a legend");
  command->app = sub;
  sub->add_option("scene", command->scene_file, "scene file (.xml or .scn, SOFA's syntax)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out,-o", command->out, "the PNG file to write")->required();
  sub->add_option("--width", command->width, "image width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 8192));
  sub->add_option("--height", command->height, "image height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 8192));
  addDataPathOption(sub);
  return command;
}

}  // namespace haystack::tools
