// `haystack phantom`: the paper's 12 datasets (4 patient-like anatomies, 3 tumours each, Table
// 1), reproducible from a seed; see tools/phantom/.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "framework/error.h"
#include "tools/haystack/commands.h"
#include "tools/phantom/anatomy.h"
#include "tools/phantom/phantom_writer.h"
#include "tools/render/scene_picture.h"

namespace haystack::tools {

namespace {

struct PhantomCommand : Command {
  std::vector<int> patients = {1, 2, 3, 4};
  long long seed = 1;
  std::string out;
  long long wall_elements = 25000;
  long long liver_elements = 15000;

  static int usage(const std::string& message) {
    std::cerr << "haystack phantom: error: " << message << "\n";
    return 2;
  }

  int run() override {
    if (patients.empty()) return usage("--patients: expected patient numbers 1 to 4");
    for (int p : patients)
      if (p < 1 || p > 4)
        return usage("--patients: patients are numbered 1 to 4, got " + std::to_string(p));
    std::vector<int> sorted = patients;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      return usage("--patients: a patient is listed twice");
    if (seed < 0 || seed > 4294967295LL)
      return usage("--seed must be in [0, 4294967295], got " + std::to_string(seed));
    for (const auto& [option, n] :
         {std::pair{"--wall-elements", wall_elements}, {"--liver-elements", liver_elements}})
      if (n < 100 || n > 5'000'000)
        return usage(std::string(option) + " must be a count in [100, 5000000], got " +
                     std::to_string(n));
    const std::filesystem::path folder(out);
    std::error_code ec;
    if (!std::filesystem::is_directory(folder)) {
      const auto parent = folder.parent_path();
      if (!parent.empty() && !std::filesystem::is_directory(parent)) {
        std::cerr << "haystack phantom: error: --out: no folder \"" << parent.string() << "\"\n";
        return 1;
      }
      std::filesystem::create_directory(folder, ec);
      if (ec) {
        std::cerr << "haystack phantom: error: --out: cannot create \"" << out
                  << "\": " << ec.message() << "\n";
        return 1;
      }
    }
    phantom::PhantomOptions options;
    options.out = out;
    options.wall_elements = static_cast<std::size_t>(wall_elements);
    options.liver_elements = static_cast<std::size_t>(liver_elements);
    try {
      for (int p : patients) {
        const phantom::Anatomy anatomy = phantom::makeAnatomy(std::uint32_t(seed), p);
        phantom::writePatient(anatomy, options, std::cout);
        // A picture of each dataset, drawn from the scene as written (as `haystack picture`).
        for (int tumour = 1; tumour <= 3; ++tumour) {
          const std::string name = "DS" + std::to_string(3 * (p - 1) + tumour);
          const std::filesystem::path dataset = folder / name;
          render::writeScenePicture((dataset / (name + ".scn")).string(),
                                    (dataset / (name + ".png")).string(), render::kPictureWidth,
                                    render::kPictureHeight, *factory);
        }
      }
    } catch (const phantom::AnatomyError& e) {
      std::cerr << "haystack phantom: error: " << e.what() << "\n";
      return 1;
    } catch (const phantom::PhantomError& e) {
      std::cerr << "haystack phantom: error: " << e.what() << "\n";
      return 1;
    } catch (const InputError& e) {  // a written scene that does not load, a picture not written
      std::cerr << "haystack phantom: error: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addPhantomCommand(CLI::App& app) {
  auto command = std::make_unique<PhantomCommand>();
  auto* sub = app.add_subcommand(
      "phantom",
      "Generate the 12 datasets DS1..DS12 of the paper (Table 1): 4 patient-like anatomies "
      "(wall, skin, ribs, liver, vessels) with 3 tumours each, meshes and scenes");
  command->app = sub;
  sub->add_option("--patients", command->patients, "patients to make, e.g. 1,3 (DSk: k = 3(p-1)+t)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--seed", command->seed, "the anatomies' seed (same seed, same files)")
      ->capture_default_str();
  sub->add_option("--out,-o", command->out,
                  "output folder (created if missing): patientN/ and DSk/ folders")
      ->required();
  sub->add_option("--wall-elements", command->wall_elements,
                  "tetrahedra wanted in each abdominal wall")
      ->capture_default_str();
  sub->add_option("--liver-elements", command->liver_elements, "tetrahedra wanted in each liver")
      ->capture_default_str();
  return command;
}

}  // namespace haystack::tools
