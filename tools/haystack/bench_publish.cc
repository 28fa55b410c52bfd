#include "tools/haystack/bench_publish.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "components/controller/needle_insertion_controller.h"
#include "framework/error.h"
#include "framework/scene_loader.h"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/lcm_publisher.h"

namespace haystack::tools {

namespace {

using Clock = std::chrono::steady_clock;

struct Sample {
  double mean = 0, median = 0, standard_error = 0;
};

Sample summarise(std::vector<double> ms) {
  Sample s;
  if (ms.empty()) return s;
  for (double v : ms) s.mean += v;
  s.mean /= static_cast<double>(ms.size());
  double var = 0;
  for (double v : ms) var += (v - s.mean) * (v - s.mean);
  if (ms.size() > 1) var /= static_cast<double>(ms.size() - 1);
  s.standard_error = std::sqrt(var / static_cast<double>(ms.size()));
  std::sort(ms.begin(), ms.end());
  s.median = ms[ms.size() / 2];
  return s;
}

std::unique_ptr<Scene> makeScene(const PublishBenchOptions& o, const Factory& factory,
                                 const std::shared_ptr<ThreadPool>& pool, bool publish) {
  SceneOptions options;
  options.init = false;
  options.pool = pool;
  auto scene = instantiateScene(parseSceneFile(o.scene), factory, options);
  if (publish) {
    std::string problem;
    auto publisher = factory.create("LCMPublisher", "", "", problem);
    if (!publisher) throw std::runtime_error(problem);
    publisher->setName("lcmPublisher");
    std::string error;
    if (!o.url.empty() && !publisher->findField("url")->read(o.url, error))
      throw std::runtime_error("--url: " + error);
    if (o.rate >= 0 && !publisher->findField("rate")->read(std::to_string(o.rate), error))
      throw std::runtime_error("--rate: " + error);
    scene->root().addComponent(std::move(publisher));
  }
  scene->init();
  return scene;
}

}  // namespace

int benchPublish(const PublishBenchOptions& o, const Factory& factory) {
  std::unique_ptr<Scene> plain, published;
  auto pool = std::make_shared<ThreadPool>(o.threads);
  try {
    plain = makeScene(o, factory, pool, false);
    published = makeScene(o, factory, pool, true);
  } catch (const SceneError&) {
    std::fprintf(stderr, "haystack bench publish: the scene could not be initialised\n");
    return 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\nhaystack bench publish: the scene could not be loaded\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haystack bench publish: error: %s\n", e.what());
    return 1;
  }
  auto* publisher = published->root().get<lcmio::LCMPublisher>();
  auto* controller = plain->root().get<components::NeedleInsertionController>(Search::kDown);

  std::printf("haystack bench publish: %s\n", o.scene.c_str());
  std::printf("  two instances stepped alternately, the second broadcasting to %s at %s\n",
              publisher->url().c_str(),
              **static_cast<const Data<double>*>(publisher->findField("rate")) > 0
                  ? (publisher->findField("rate")->print() + " Hz").c_str()
                  : "every step");
  std::fflush(stdout);
  std::vector<double> without_ms, with_ms;
  for (int i = 0; i < o.max_steps; ++i) {
    // Alternating which goes first cancels what the order itself costs (caches, the pool).
    auto time = [](Scene& s) {
      const auto t0 = Clock::now();
      s.step();
      return 1e3 * std::chrono::duration<double>(Clock::now() - t0).count();
    };
    if (i % 2 == 0) {
      without_ms.push_back(time(*plain));
      with_ms.push_back(time(*published));
    } else {
      with_ms.push_back(time(*published));
      without_ms.push_back(time(*plain));
    }
    if (plain->diagnostics().errorCount() > 0 || published->diagnostics().errorCount() > 0) {
      std::fprintf(stderr, "haystack bench publish: stopped at step %d after errors\n", i + 1);
      return 1;
    }
    if (controller && controller->status() != components::InsertionStatus::kInserting) break;
  }
  publisher->publishHeldBack();
  publisher->flush(5.0);
  const auto stats = publisher->stats();
  const Sample a = summarise(without_ms), b = summarise(with_ms);
  const int steps = static_cast<int>(with_ms.size());
  // Step i of both instances is the same physics: the paired differences carry the cost, not
  // the spread of step times along the insertion.
  std::vector<double> differences;
  for (std::size_t i = 0; i < with_ms.size(); ++i)
    differences.push_back(with_ms[i] - without_ms[i]);
  const Sample d = summarise(differences);
  const double overhead = 100.0 * d.mean / a.mean;
  const double error = 100.0 * d.standard_error / a.mean;
  const double gathering_ms = 1e3 * publisher->gatheringSeconds() / steps;
  const double sending_ms = 1e3 * stats.sending_seconds / steps;
  std::printf("  %d steps each (%s)\n", steps,
              controller ? components::insertionStatusName(controller->status()) : "");
  std::printf("  %-28s %9.2f ms mean  %9.2f median\n", "step without publisher", a.mean, a.median);
  std::printf("  %-28s %9.2f ms mean  %9.2f median\n", "step with publisher", b.mean, b.median);
  std::printf(
      "  %-28s %+8.2f %%  (+- %.2f %%, one standard error of the paired steps; goal: "
      "under 2 %%)\n",
      "difference", overhead, error);
  std::printf("  breakdown, per step:\n");
  std::printf("    %-40s %8.3f ms  (%.3f %% of a step)\n", "gathering on the step's thread",
              gathering_ms, 100.0 * gathering_ms / a.mean);
  std::printf("    %-40s %8.3f ms  (%.3f %% of a step, on its own thread)\n",
              "encoding and sending", sending_ms, 100.0 * sending_ms / a.mean);
  std::printf(
      "  %ld messages sent, %.2f MB (%.1f kB a step), %ld replaced by newer, %ld dropped, "
      "%ld failed\n",
      stats.sent, stats.bytes / 1e6, stats.bytes / 1e3 / steps, stats.replaced, stats.dropped,
      stats.failed);
  return 0;
}

}  // namespace haystack::tools
