#include "plugins/planning/plan_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace haystack::planning {

namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json millimetres(const Vec3& v) { return {1e3 * v.x(), 1e3 * v.y(), 1e3 * v.z()}; }

std::ofstream openForWriting(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write \"" + path + "\"");
  out.precision(9);
  return out;
}

std::string fileStem(const std::string& path) {
  std::string stem;
  for (char c : path) stem += (c == '/' ? '_' : c);
  while (!stem.empty() && stem.front() == '_') stem.erase(stem.begin());
  return stem.empty() ? "root" : stem;
}

}  // namespace

nlohmann::json settingsJson(const InsertionSettings& s) {
  const DirectionAngles a = directionAngles(s.direction);
  return {{"entry_m", vec(s.entry)},
          {"entry_mm", millimetres(s.entry)},
          {"direction", vec(s.direction)},
          {"azimuth_rad", a.azimuth},
          {"tilt_rad", a.tilt},
          {"azimuth_deg", a.azimuth * 180 / M_PI},
          {"tilt_deg", a.tilt * 180 / M_PI},
          {"depth_m", s.depth},
          {"depth_mm", 1e3 * s.depth},
          {"tip_m", vec(s.entry + s.depth * s.direction)}};
}

nlohmann::json termsJson(const CostTerms& t) {
  return {{"f", t.total},
          {"f1_vessels", t.vessels},
          {"f2_bones", t.bones},
          {"f3_ablation", t.ablation},
          {"f4_depth", t.depth}};
}

nlohmann::json evaluationJson(const Evaluation& e) {
  nlohmann::json j = {
      {"simulation", e.index},
      {"phase", e.phase},
      {"iteration", e.iteration},
      {"settings", settingsJson(e.settings)},
      {"outcome", outcomeName(e.outcome)},
      {"reason", e.reason},
      {"cost", termsJson(e.terms)},
      {"tip_m", vec(e.tip)},
      {"target_centre_before_m", vec(e.target_centre_before)},
      {"target_centre_after_m", vec(e.target_centre_after)},
      {"target_motion_mm", 1e3 * (e.target_centre_after - e.target_centre_before).norm()},
      {"closest_on_path_m", vec(e.closest_on_path)},
      {"steps", e.steps},
      {"setup_s", e.setup_seconds},
      {"simulation_s", e.simulation_seconds}};
  j["distance_to_centre_mm"] =
      std::isfinite(e.distance_to_centre) ? nlohmann::json(1e3 * e.distance_to_centre) : nullptr;
  return j;
}

nlohmann::json deformablePlanJson(const DeformablePlan& plan) {
  nlohmann::json evaluations = nlohmann::json::array();
  for (const Evaluation& e : plan.evaluations) evaluations.push_back(evaluationJson(e));
  return {{"method", plan.method},
          {"initial", evaluationJson(plan.initial)},
          {"best", evaluationJson(plan.best)},
          {"simulations", plan.simulations},
          {"seconds", plan.seconds},
          {"stop_reason", plan.stop_reason},
          {"evaluations", evaluations}};
}

void writeSlicerLine(const std::string& path, const std::string& name, const Vec3& entry,
                     const Vec3& target, const Mat3& scene_to_lps) {
  auto point = [&scene_to_lps](const char* id, const char* label, const Vec3& p) {
    return nlohmann::json{{"id", id},
                          {"label", label},
                          {"position", millimetres(scene_to_lps * p)},
                          {"orientation", {-1, 0, 0, 0, -1, 0, 0, 0, 1}},
                          {"selected", true},
                          {"locked", false},
                          {"visibility", true},
                          {"positionStatus", "defined"}};
  };
  const nlohmann::json markups = {
      {"@schema",
       "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
       "Resources/Schema/markups-schema-v1.0.3.json#"},
      {"markups",
       {{{"type", "Line"},
         {"coordinateSystem", "LPS"},
         {"coordinateUnits", "mm"},
         {"locked", false},
         {"fixedNumberOfControlPoints", true},
         {"labelFormat", name},
         {"controlPoints", {point("1", "entry", entry), point("2", "target", target)}},
         {"measurements",
          {{{"name", "length"},
            {"enabled", true},
            {"value", 1e3 * (target - entry).norm()},
            {"units", "mm"},
            {"printFormat", "%-#4.4g%s"}}}}}}}};
  auto out = openForWriting(path);
  out << markups.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write \"" + path + "\"");
}

void writeVtkPolyData(const std::string& path, const std::vector<Vec3>& points,
                      const std::vector<Triangle>& triangles,
                      const std::vector<std::vector<Index>>& lines, const std::string& title) {
  auto out = openForWriting(path);
  out << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << points.size() << " double\n";
  for (const Vec3& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  if (!triangles.empty()) {
    out << "POLYGONS " << triangles.size() << " " << 4 * triangles.size() << "\n";
    for (const Triangle& t : triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  if (!lines.empty()) {
    std::size_t size = 0;
    for (const auto& l : lines) size += l.size() + 1;
    out << "LINES " << lines.size() << " " << size << "\n";
    for (const auto& l : lines) {
      out << l.size();
      for (Index i : l) out << " " << i;
      out << "\n";
    }
  }
  if (!out) throw std::runtime_error("cannot write \"" + path + "\"");
}

std::vector<std::string> writeModelVtk(const std::string& dir, const std::string& prefix,
                                       const ModelSnapshot& model) {
  std::vector<std::string> written;
  for (const auto& object : model.objects) {
    std::vector<std::vector<Index>> lines;
    for (const Edge& e : object.edges) lines.push_back({e[0], e[1]});
    const std::string file = dir + "/" + prefix + "_" + fileStem(object.path) + ".vtk";
    writeVtkPolyData(file, object.points, object.triangles, lines, prefix + " " + object.path);
    written.push_back(file);
  }
  return written;
}

void writePolylineVtk(const std::string& path, const std::vector<Vec3>& points,
                      const std::string& title) {
  std::vector<Index> line(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) line[i] = static_cast<Index>(i);
  writeVtkPolyData(path, points, {}, {line}, title);
}

}  // namespace haystack::planning
