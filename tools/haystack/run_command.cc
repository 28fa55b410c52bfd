#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/data.h"
#include "framework/scene_loader.h"
#include "plugins/lcm/lcm_publisher.h"
#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void printDiagnostic(const Diagnostic& d, bool verbose) {
  if (d.severity == Severity::kInfo && !verbose) return;
  std::cerr << d.format() << "\n";
}

/// A one-line progress bar on a terminal; nothing when stderr is a file or a pipe.
class ProgressBar {
 public:
  ProgressBar(int total, bool enabled) : total_(total), enabled_(enabled && isatty(2)) {}
  void update(int done, double elapsed) {
    if (!enabled_) return;
    const int percent = total_ > 0 ? done * 100 / total_ : 100;
    if (percent == last_percent_ && done != total_) return;
    last_percent_ = percent;
    constexpr int kWidth = 40;
    const int filled = total_ > 0 ? done * kWidth / total_ : kWidth;
    const double rate = elapsed > 0 ? done / elapsed : 0.0;
    std::fprintf(stderr, "\r[%s%s] %3d%% %d/%d steps, %.1f steps/s",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(),
                 percent, done, total_, rate);
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  void interrupt() {
    if (enabled_ && last_percent_ >= 0) std::fputc('\n', stderr);
  }

 private:
  int total_;
  bool enabled_;
  int last_percent_ = -1;
};

std::string fileStem(const std::string& path) {
  std::string stem = path;
  std::replace(stem.begin(), stem.end(), '/', '_');
  while (!stem.empty() && stem.front() == '_') stem.erase(stem.begin());
  return stem.empty() ? "root" : stem;
}

struct RunCommand : Command {
  std::string scene_file;
  int steps = 100;
  double dt = 0;
  std::string vtk_dir;
  int every = 1;
  std::string state_file;
  bool quiet = false;
  bool verbose = false;
  int threads = 0;
  std::string lcm_url;
  double lcm_rate = -1;
  CLI::Option* lcm_app = nullptr;

  int run() override {
    const auto start = Clock::now();
    std::unique_ptr<Scene> scene;
    try {
      const SceneDescription description = parseSceneFile(scene_file);
      SceneOptions options;
      options.init = false;
      options.pool = std::make_shared<ThreadPool>(threads);
      scene = instantiateScene(description, *factory, options);
    } catch (const InputError& e) {
      std::cerr << e.what();
      if (std::string(e.what()).back() != '\n') std::cerr << "\n";
      std::cerr << "haystack run: the scene could not be loaded\n";
      return 1;
    }
    for (const auto& d : scene->diagnostics().messages()) printDiagnostic(d, verbose);
    const bool be_verbose = verbose;
    scene->diagnostics().setEcho(
        [be_verbose](const Diagnostic& d) { printDiagnostic(d, be_verbose); });

    if (dt > 0) static_cast<Data<double>*>(scene->root().findField("dt"))->setValue(dt);
    if (!vtk_dir.empty() && !addExporters(*scene)) return 1;
    if (lcm_app->count() > 0 && !addPublisher(*scene)) return 1;
    try {
      scene->init();
    } catch (const SceneError&) {
      // The errors were printed as they were reported.
      std::cerr << "haystack run: the scene could not be initialised\n";
      return 1;
    }
    const double load_seconds = secondsSince(start);

    ProgressBar bar(steps, !quiet);
    std::vector<double> step_seconds;
    step_seconds.reserve(steps);
    const auto run_start = Clock::now();
    for (int i = 0; i < steps; ++i) {
      const auto t0 = Clock::now();
      bool failed = false;
      try {
        scene->step();
      } catch (const SimulationError&) {
        failed = true;  // its errors were printed as they were reported
      }
      step_seconds.push_back(secondsSince(t0));
      if (failed || scene->diagnostics().errorCount() > 0) {
        bar.interrupt();
        std::cerr << "haystack run: stopped at step " << (i + 1) << " (t = " << scene->time()
                  << " s) after errors\n";
        return 1;
      }
      bar.update(i + 1, secondsSince(run_start));
    }
    const double run_seconds = secondsSince(run_start);

    // The last step, whatever the rate, and what is still queued, before the scene goes.
    std::vector<lcmio::LCMPublisher*> publishers;
    scene->root().forEachComponent([&](Component& c) {
      if (auto* p = dynamic_cast<lcmio::LCMPublisher*>(&c)) publishers.push_back(p);
    });
    for (auto* p : publishers) {
      p->publishHeldBack();
      if (!p->flush(5.0))
        std::cerr << "haystack run: warning: " << p->path()
                  << ": messages still queued after 5 s were dropped\n";
    }

    if (!state_file.empty() && !writeState(*scene)) return 1;
    // The end of the run (an exporter's last file), while its errors can still be told.
    scene->root().forEachComponent([](Component& c) { c.cleanup(); });
    if (scene->diagnostics().errorCount() > 0) {
      std::cerr << "haystack run: errors at the end of the run\n";
      return 1;
    }
    if (!quiet) printSummary(*scene, load_seconds, run_seconds, step_seconds);
    if (!quiet)
      for (auto* p : publishers) printPublisher(*p, static_cast<int>(step_seconds.size()));
    return 0;
  }

  /// --lcm: the scene's LCMPublishers publish to the URL given; a scene without one gets one.
  bool addPublisher(Scene& scene) {
    std::vector<Component*> existing;
    scene.root().forEachComponent([&](Component& c) {
      if (dynamic_cast<lcmio::LCMPublisher*>(&c)) existing.push_back(&c);
    });
    auto set = [&](Component& c, const char* field, const std::string& value) {
      std::string error;
      if (c.findField(field)->read(value, error)) return true;
      std::cerr << "haystack run: error: --lcm: " << field << " \"" << value << "\": " << error
                << "\n";
      return false;
    };
    if (existing.empty()) {
      std::string problem;
      auto publisher = factory->create("LCMPublisher", "", "", problem);
      if (!publisher) {
        std::cerr << "haystack run: error: --lcm: " << problem << "\n";
        return false;
      }
      publisher->setName("lcmPublisher");
      existing.push_back(publisher.get());
      scene.root().addComponent(std::move(publisher));
    } else {
      for (auto* c : existing)
        std::cerr << "haystack run: --lcm: " << c->path() << " publishes to " << lcm_url << "\n";
    }
    for (auto* c : existing) {
      if (!set(*c, "url", lcm_url)) return false;
      if (lcm_rate >= 0 && !set(*c, "rate", std::to_string(lcm_rate))) return false;
    }
    return true;
  }

  void printPublisher(const lcmio::LCMPublisher& p, int steps_run) {
    const auto stats = p.stats();
    std::fprintf(stdout,
                 "  LCM          %ld messages, %.1f MB to %s (channels %s*), %ld replaced by "
                 "newer, %ld dropped, %ld failed\n",
                 stats.sent, stats.bytes / 1e6, p.url().c_str(), p.channelPrefix().c_str(),
                 stats.replaced, stats.dropped, stats.failed);
    std::fprintf(stdout,
                 "               %.3f ms a step gathering on the step's thread, %.3f ms a "
                 "message sending on its own\n",
                 steps_run > 0 ? 1e3 * p.gatheringSeconds() / steps_run : 0.0,
                 stats.sent > 0 ? 1e3 * stats.sending_seconds / stats.sent : 0.0);
  }

  bool addExporters(Scene& scene) {
    std::error_code ec;
    std::filesystem::create_directories(vtk_dir, ec);
    if (ec) {
      std::cerr << "haystack run: error: --export-vtk: cannot create \"" << vtk_dir
                << "\": " << ec.message() << "\n";
      return false;
    }
    bool ok = true;
    scene.root().forEachNode([&](Node& node) {
      auto* state = node.get<BaseMechanicalState>();
      if (!state) return;
      std::string problem;
      auto exporter = factory->create("VTKExporter", "", "", problem);
      if (!exporter) {
        ok = false;
        return;
      }
      exporter->setName("exportVtk");
      std::string error;
      const std::string prefix =
          (std::filesystem::path(vtk_dir) / fileStem(state->path())).string();
      // Legacy .vtk files of every cell, the initial state first: <prefix>_<k>.vtk.
      ok &= exporter->findField("filename")->read(prefix + ".vtk", error);
      ok &= exporter->findField("XMLformat")->read("0", error);
      for (const char* cells : {"edges", "triangles", "quads", "tetras", "hexas"})
        ok &= exporter->findField(cells)->read("1", error);
      ok &= exporter->findField("exportAtBegin")->read("1", error);
      ok &= exporter->findField("exportEveryNumberOfSteps")->read(std::to_string(every), error);
      node.addComponent(std::move(exporter));
    });
    return ok;
  }

  bool writeState(Scene& scene) {
    std::ofstream out(state_file);
    if (!out) {
      std::cerr << "haystack run: error: --print-state: cannot write \"" << state_file << "\"\n";
      return false;
    }
    scene.root().forEachComponent([&](Component& c) {
      auto* state = dynamic_cast<BaseMechanicalState*>(&c);
      if (!state) return;
      out << "# " << state->path() << " (" << state->className() << " " << state->templateName()
          << ", " << state->size() << " nodes)\n";
      out << "T= " << scene.time() << "\n";
      out << "  X= " << state->printPosition(17) << "\n";
      out << "  V= " << state->printVelocity(17) << "\n";
    });
    return static_cast<bool>(out);
  }

  void printSummary(Scene& scene, double load_seconds, double run_seconds,
                    const std::vector<double>& step_seconds) {
    std::vector<double> sorted = step_seconds;
    std::sort(sorted.begin(), sorted.end());
    auto ms = [](double s) { return s * 1e3; };
    std::size_t dofs = 0, states = 0;
    scene.root().forEachComponent([&](Component& c) {
      if (auto* s = dynamic_cast<BaseMechanicalState*>(&c)) {
        dofs += s->numDofs();
        ++states;
      }
    });
    std::fprintf(stdout, "haystack run: %s\n", scene_file.c_str());
    std::fprintf(stdout, "  %d steps of %g s, simulated time %g s, %zu DoFs in %zu states\n",
                 static_cast<int>(step_seconds.size()), scene.dt(), scene.time(), dofs, states);
    std::fprintf(stdout, "  load + init  %10.3f ms\n", ms(load_seconds));
    std::fprintf(stdout, "  steps        %10.3f ms total\n", ms(run_seconds));
    if (!sorted.empty()) {
      double sum = 0;
      for (double s : sorted) sum += s;
      std::fprintf(stdout, "  per step     %10.3f ms mean, %.3f median, %.3f min, %.3f max\n",
                   ms(sum / sorted.size()), ms(sorted[sorted.size() / 2]), ms(sorted.front()),
                   ms(sorted.back()));
      std::fprintf(stdout, "  rate         %10.1f steps/s, %.2fx real time\n",
                   sorted.size() / run_seconds, scene.time() / run_seconds);
    }
    if (!state_file.empty())
      std::fprintf(stdout, "  final state written to %s\n", state_file.c_str());
    if (!vtk_dir.empty()) std::fprintf(stdout, "  VTK files written to %s\n", vtk_dir.c_str());
  }
};

}  // namespace

std::unique_ptr<Command> addRunCommand(CLI::App& app) {
  auto command = std::make_unique<RunCommand>();
  auto* sub = app.add_subcommand("run", "Load a scene and simulate it headless");
  command->app = sub;
  sub->add_option("scene", command->scene_file, "scene file (.xml or .scn, SOFA's syntax)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--steps,-n", command->steps, "number of time steps to simulate")
      ->capture_default_str()
      ->check(kNonNegativeNumber);
  sub->add_option("--dt", command->dt, "time step in s, replacing the scene's root dt")
      ->check(kPositiveNumber);
  auto* vtk =
      sub->add_option("--export-vtk", command->vtk_dir,
                      "write every mechanical object (with its mesh) as VTK files into DIR");
  sub->add_option("--every", command->every, "with --export-vtk: steps between two files")
      ->capture_default_str()
      ->check(kPositiveNumber)
      ->needs(vtk);
  sub->add_option("--print-state", command->state_file,
                  "write the final positions and velocities of every mechanical object to FILE "
                  "(SOFA's WriteState syntax, 17 digits)");
  sub->add_option("--threads", command->threads,
                  "threads for the work inside a step (parallelODESolving); 0: one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  command->lcm_app =
      sub->add_option("--lcm", command->lcm_url,
                      "broadcast the needle and the surfaces over LCM at this URL, e.g. "
                      "udpm://239.255.76.67:7667?ttl=0 (\"\": $LCM_DEFAULT_URL or that one); "
                      "watch with `haystack monitor`")
          ->expected(0, 1);
  sub->add_option("--lcm-rate", command->lcm_rate,
                  "with --lcm: messages a second on each channel (default 30; 0: every step)")
      ->check(kNonNegativeNumber);
  addDataPathOption(sub);
  sub->add_flag("--quiet,-q", command->quiet, "no progress bar and no timing summary");
  sub->add_flag("--verbose,-v", command->verbose, "also print information messages");
  return command;
}

}  // namespace haystack::tools
