// `haystack scene build`: an insertion scene from a user's segmented surface meshes; see
// tools/scene/scene_builder.h.

#include <array>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "tools/haystack/commands.h"
#include "tools/render/scene_picture.h"
#include "tools/scene/scene_builder.h"

namespace haystack::tools {

namespace {

struct SceneCommand : Command {
  CLI::App* build = nullptr;
  scene::SceneBuildOptions options;
  std::vector<double> tumour_centre, tumour_radii;
  std::string units = "mm";
  long long wall_elements = 25000, liver_elements = 15000;
  std::optional<double> wall_thickness, wall_radius, fixed_radius;

  static int usage(const std::string& message) {
    std::cerr << "haystack scene build: error: " << message << "\n";
    return 2;
  }

  int run() override {
    if (!build->parsed()) {
      std::cerr << app->help();
      return 2;
    }
    static const std::map<std::string, double> kUnits = {{"mm", 1e-3}, {"cm", 1e-2}, {"m", 1}};
    const auto unit = kUnits.find(units);
    if (unit == kUnits.end()) return usage("--units must be mm, cm or m, got \"" + units + "\"");
    scene::SceneBuildOptions o = options;
    o.metres_per_unit = unit->second;
    if (o.tumour.empty() == tumour_centre.empty())
      return usage("give either --tumor FILE or --tumor-center X,Y,Z with --tumor-radii A,B,C");
    if (!tumour_centre.empty()) {
      if (tumour_centre.size() != 3) return usage("--tumor-center takes three numbers X,Y,Z");
      if (tumour_radii.size() != 3) return usage("--tumor-radii takes three numbers A,B,C");
      for (double r : tumour_radii)
        if (!(r > 0)) return usage("--tumor-radii must be > 0");
      o.tumour_centre = Vec3(tumour_centre[0], tumour_centre[1], tumour_centre[2]);
      o.tumour_radii = {tumour_radii[0], tumour_radii[1], tumour_radii[2]};
    } else if (!tumour_radii.empty()) {
      return usage("--tumor-radii goes with --tumor-center, not with --tumor");
    }
    for (const auto& [option, n] :
         {std::pair{"--wall-elements", wall_elements}, {"--liver-elements", liver_elements}})
      if (n < 100 || n > 5'000'000)
        return usage(std::string(option) + " must be a count in [100, 5000000], got " +
                     std::to_string(n));
    o.wall_elements = std::size_t(wall_elements);
    o.liver_elements = std::size_t(liver_elements);
    for (const auto& [option, given, target] :
         {std::tuple{"--wall-thickness", wall_thickness, &o.wall_thickness},
          {"--wall-radius", wall_radius, &o.wall_radius},
          {"--fixed-radius", fixed_radius, &o.fixed_radius}}) {
      if (!given) continue;
      if (!(*given > 0)) return usage(std::string(option) + " must be > 0");
      *target = *given * o.metres_per_unit;
    }
    const std::filesystem::path out(o.out);
    try {
      scene::buildScene(o, std::cout);
      // What the user gets, at a glance (the datasets' pictures are drawn the same way).
      render::writeScenePicture((out / "scene.scn").string(), (out / "scene.png").string(),
                                render::kPictureWidth, render::kPictureHeight, *factory);
      std::cout << "drew " << (out / "scene.png").string() << "\n";
    } catch (const scene::SceneBuildError& e) {
      std::cerr << "haystack scene build: error: " << e.what() << "\n";
      return 1;
    } catch (const InputError& e) {  // the picture: the scene written does not load, or no PNG
      std::cerr << "haystack scene build: error: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addSceneCommand(CLI::App& app) {
  auto command = std::make_unique<SceneCommand>();
  auto* scene = app.add_subcommand("scene", "Make scenes from a user's data (see `scene build`)");
  scene->require_subcommand(1);
  command->app = scene;
  auto* b = scene->add_subcommand(
      "build",
      "Build a needle-insertion scene from segmented surface meshes (OBJ, STL, PLY, VTK, MSH; "
      "e.g. exported from 3D-IRCADb): the surfaces are checked and repaired, the liver and an "
      "abdominal wall under the skin are meshed into tetrahedra, the liver is fixed where the "
      "vessels reach its surface. Lengths are in the files' unit (--units).");
  command->build = b;
  auto& o = command->options;
  b->add_option("--skin", o.skin, "the skin's surface (may be open at the CT's cut planes)")
      ->required()
      ->check(CLI::ExistingFile);
  b->add_option("--liver", o.liver, "the liver's closed surface")
      ->required()
      ->check(CLI::ExistingFile);
  b->add_option("--vessels", o.vessels, "vessel surfaces, comma-separated (follow the liver)")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  b->add_option("--bones", o.bones, "bone surfaces (ribs...), comma-separated: obstacles")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  b->add_option("--organs", o.organs, "other organs' surfaces, comma-separated: obstacles")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  b->add_option("--tumor,--tumour", o.tumour, "the tumour's closed surface")
      ->check(CLI::ExistingFile);
  b->add_option("--tumor-center,--tumour-centre", command->tumour_centre,
                "an ellipsoidal tumour's centre X,Y,Z instead")
      ->delimiter(',');
  b->add_option("--tumor-radii,--tumour-radii", command->tumour_radii,
                "its radii A,B,C along x, y, z")
      ->delimiter(',');
  b->add_option("--units", command->units, "the files' length unit: mm, cm or m")
      ->capture_default_str();
  b->add_option("--out,-o", o.out, "output folder (created if missing)")->required();
  b->add_option("--wall-elements", command->wall_elements, "tetrahedra wanted in the wall")
      ->capture_default_str();
  b->add_option("--liver-elements", command->liver_elements, "tetrahedra wanted in the liver")
      ->capture_default_str();
  b->add_option("--wall-thickness", command->wall_thickness,
                "the abdominal wall's thickness under the skin (default 25 mm)");
  b->add_option("--wall-radius", command->wall_radius,
                "the wall covers the skin within this of the entry point (default 150 mm)");
  b->add_option("--fixed-radius", command->fixed_radius,
                "liver nodes within this of where a vessel enters are fixed (default 20 mm)");
  return command;
}

}  // namespace haystack::tools
