#include "tools/haystack/plan_output.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "tools/render/plan_pictures.h"

namespace haystack::tools {

using namespace planning;

namespace {

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

std::string mm(const Vec3& p) {
  return format("(%.1f, %.1f, %.1f) mm", 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z());
}

std::string termsText(const CostTerms& t) {
  return format("f1 vessels %.3f, f2 bones %.3f, ", t.vessels, t.bones) +
         format("f3 ablation %.3f", t.ablation);
}

std::string outcomeText(const Evaluation& e) {
  std::string text = outcomeName(e.outcome);
  if (std::isfinite(e.distance_to_centre))
    text += format(" (the path passes %.1f mm from the deformed target's centre",
                   1e3 * e.distance_to_centre) +
            format("; the target moved %.1f mm)",
                   1e3 * (e.target_centre_after - e.target_centre_before).norm());
  if (!e.reason.empty() && e.outcome != Outcome::kReachedTarget) text += ": " + e.reason;
  return text;
}

}  // namespace

const char* methodName(const std::string& method) {
  if (method == "hst") return "Haystack";
  if (method == "dh") return "Nelder-Mead downhill simplex (DH)";
  if (method == "ex") return "exhaustive search (EX)";
  if (method == "static") return "static plan";
  return "?";
}

ProgressPrinter::ProgressPrinter(bool quiet, bool terminal)
    : quiet_(quiet), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

void ProgressPrinter::update(const PlanProgress& p) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string line = "[" + p.method + "] " + p.phase;
  line += format("  iteration %.0f  simulations %.0f", p.iteration, p.simulations);
  line += format("  best f %.3f  %.1f s", p.best_f, elapsed);
  if (p.last) {
    line += std::string("  last: ") + outcomeName(p.last->outcome);
    if (std::isfinite(p.last->distance_to_centre))
      line += format(", %.1f mm from the centre", 1e3 * p.last->distance_to_centre);
    line += format(", f %.3f", p.last->f());
  }
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    open_ = true;
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void ProgressPrinter::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

void printPlan(const PlanRun& run, std::ostream& out) {
  const StaticPlan& s = run.static_plan;
  const PathEvaluation& best_static = s.bestOptimum().optimum;
  out << format("static plan: insertion zone of %.0f skin points (%.0f feasible), ",
                static_cast<double>(s.zone.samples.size()), s.zone.feasible)
      << s.selection.components.size() << " component(s), "
      << format("Nelder-Mead %.0f evaluations, %.2f s\n", s.evaluations, run.static_seconds);
  for (const auto& t : s.zone.removed)
    out << "  removed: " << t.samples << " paths " << t.tally << "\n";
  out << format("  IS_Sopt: f %.3f (", best_static.f()) << termsText(best_static.terms) << ")\n";
  const Evaluation& initial = run.staticSimulated();
  out << "  simulated (T_D): " << outcomeText(initial) << format(", f %.3f\n", initial.f());

  const Evaluation& r = run.result();
  const DirectionAngles a = directionAngles(r.settings.direction);
  out << "planned insertion (" << methodName(run.request.method) << "):\n";
  out << "  entry point  " << mm(r.settings.entry) << ", the scene's frame\n";
  out << "  direction    "
      << format("azimuth %.2f deg, tilt %.2f deg from -z; ", a.azimuth * 180 / M_PI,
                a.tilt * 180 / M_PI)
      << format("unit vector (%.4f, %.4f, %.4f)\n", r.settings.direction.x(),
                r.settings.direction.y(), r.settings.direction.z());
  out << "  depth        " << format("%.1f mm (the tip planned at ", 1e3 * r.settings.depth)
      << mm(r.settings.entry + r.settings.depth * r.settings.direction) << ")\n";
  out << "  outcome      " << outcomeText(r) << "\n";
  out << "  f            " << format("%.3f (", r.f()) << termsText(r.terms) << ")\n";
  const InsertionSimulator::Costs c = run.simulator->costs();
  const double per = c.simulations > 0 ? 1.0 / c.simulations : 0;
  out << "  simulations  " << run.plan.simulations << " (" << run.plan.stop_reason << ")\n";
  out << format("  time         %.1f s in all: loading %.1f s, static plan %.2f s, ", run.seconds,
                run.load_seconds, run.static_seconds)
      << format("deformable %.1f s on %.0f thread(s)\n", run.plan.seconds, run.threads);
  out << format("  per simulation: set-up %.3f s, simulation %.2f s, ", c.setup_seconds * per,
                c.simulation_seconds * per)
      << format("%.0f steps; %.0f instance(s) made in ",
                c.simulations ? double(c.steps) / c.simulations : 0.0, c.instances)
      << format("%.1f s\n", c.instance_seconds);
}

namespace {

render::NamedSurface named(const TriangleSurface& s, const std::string& name = "") {
  return {name.empty() ? s.name : name, s.points, s.triangles};
}

/// "Portal vein" from "/Liver/PortalVein/surface": the node's name in words.
std::string surfaceLabel(const std::string& path) {
  std::string node = path;
  const std::size_t last = node.rfind('/');
  if (last != std::string::npos && last > 0) node = node.substr(0, last);
  node = node.substr(node.rfind('/') + 1);
  std::string out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const char c = node[i];
    if (i > 0 && std::isupper(static_cast<unsigned char>(c))) {
      out += ' ';
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

int writePlanPictures(PlanRun& run, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string stem = std::filesystem::path(run.request.scene).stem().string();
  const PlanningGeometry& g = run.simulator->staticGeometry();
  const StaticPlan& s = run.static_plan;

  // The cost map (Fig. 2): phase 2's f on the zone, the components, phase 3's optima.
  render::CostMapPicture map;
  map.title = stem + ": insertion zone, cost map and components";
  for (const ZoneSample& sample : s.zone.samples) {
    map.zone_points.push_back(sample.point);
    map.f.push_back(sample.feasible() ? sample.terms.total : std::nan(""));
  }
  map.zone_triangles = s.zone.triangles;
  map.component.assign(s.zone.samples.size(), -1);
  for (std::size_t k = 0; k < s.selection.components.size(); ++k)
    for (Index i : s.selection.components[k].samples) map.component[i] = static_cast<int>(k);
  map.skin = named(g.skin, "Skin");
  map.target = named(g.target, "Tumour");
  for (const auto& b : g.bones) map.bones.push_back(named(b, surfaceLabel(b.name)));
  for (const auto& v : g.vessels) map.vessels.push_back(named(v, surfaceLabel(v.name)));
  for (std::size_t k = 0; k < s.optima.size(); ++k) {
    const InsertionSettings& o = s.optima[k].optimum.settings;
    map.optima.push_back({o.entry, o.entry + o.depth * o.direction, s.optima[k].optimum.f(),
                          static_cast<int>(k) == s.best, static_cast<int>(k)});
  }
  render::writeCostMapPicture(map, dir + "/" + stem + "_cost_map.png", 1200, 600);

  // The trajectories: static (straight, and simulated) and planned, over G_S and G_D.
  const PlanRun::Replay& replay = replayPlanned(run);
  const PlanningGeometry& d = replay.insertion.deformed;
  render::TrajectoryPicture picture;
  picture.title =
      stem + ": static plan and planned insertion (" + methodName(run.request.method) + ")";
  picture.surfaces.push_back({render::AnatomyKind::kSkin, named(g.skin, "Skin"), {}});
  picture.surfaces.push_back(
      {render::AnatomyKind::kTarget, named(g.target, "Tumour"), named(d.target, "Tumour")});
  for (std::size_t i = 0; i < g.vessels.size(); ++i)
    picture.surfaces.push_back(
        {render::AnatomyKind::kVessel, named(g.vessels[i], surfaceLabel(g.vessels[i].name)),
         i < d.vessels.size() ? named(d.vessels[i], surfaceLabel(g.vessels[i].name))
                              : render::NamedSurface{}});
  for (const auto& b : g.bones)
    picture.surfaces.push_back({render::AnatomyKind::kBone, named(b, surfaceLabel(b.name)), {}});
  for (const auto& o : g.organs)
    picture.surfaces.push_back({render::AnatomyKind::kOrgan, named(o, surfaceLabel(o.name)), {}});
  const InsertionSettings& is = s.bestSettings();
  picture.lines.push_back({"static plan (straight)",
                           "",
                           {is.entry, is.entry + is.depth * is.direction},
                           render::Rgb{20, 20, 20},
                           2,
                           true});
  picture.lines.push_back({"static plan simulated", outcomeName(run.staticSimulated().outcome),
                           run.staticSimulated().needle, render::Rgb{215, 40, 30}, 3, false});
  picture.lines.push_back({"planned, simulated", outcomeName(run.result().outcome),
                           replay.insertion.needle, render::Rgb{20, 90, 230}, 3, false});
  picture.direction = is.direction;
  render::writeTrajectoryPicture(picture, dir + "/" + stem + "_trajectories.png", 1440, 560);
  return 2;
}

}  // namespace haystack::tools
