#pragma once

// What a plan leaves behind for its users (docs/planning.md): the JSON report's pieces, the
// trajectory as a 3D Slicer markups line, and legacy VTK files of models and trajectories for
// ParaView.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plugins/planning/candidate_evaluator.h"
#include "plugins/planning/insertion_simulator.h"

namespace haystack::planning {

/// Insertion settings as a report gives them: the entry point in m and mm (the scene's frame),
/// the direction as a unit vector and as the guide's two angles (rad and degrees), the depth.
nlohmann::json settingsJson(const InsertionSettings& settings);
nlohmann::json termsJson(const CostTerms& terms);
/// One evaluated candidate: settings, outcome and reason, f and its terms, the tip, the target's
/// centre before and after, E_D and its distance, steps and times.
nlohmann::json evaluationJson(const Evaluation& evaluation);
/// A deformable plan: method, initial and best candidates, every evaluation, totals.
nlohmann::json deformablePlanJson(const DeformablePlan& plan);

/// Writes a 3D Slicer markups file (.mrk.json, schema v1.0.3) with one Line of two control
/// points, `entry` and `target` (m, the scene's frame), in millimetres in the patient's LPS
/// frame: p_LPS = scene_to_lps · p (PlanningProblem::sceneToLps()). Throws std::runtime_error
/// when the file cannot be written.
void writeSlicerLine(const std::string& path, const std::string& name, const Vec3& entry,
                     const Vec3& target, const Mat3& scene_to_lps);

/// Writes a legacy VTK POLYDATA file (ASCII) with points (m), triangles and line cells (each a
/// polyline through point indices). Throws std::runtime_error when it cannot be written.
void writeVtkPolyData(const std::string& path, const std::vector<Vec3>& points,
                      const std::vector<Triangle>& triangles,
                      const std::vector<std::vector<Index>>& lines, const std::string& title);

/// Every object of `model` as `dir/prefix_<path>.vtk` (its surface, or its line for the needle);
/// returns the files written.
std::vector<std::string> writeModelVtk(const std::string& dir, const std::string& prefix,
                                       const ModelSnapshot& model);

/// A polyline (a trajectory) as a VTK file of one line cell.
void writePolylineVtk(const std::string& path, const std::vector<Vec3>& points,
                      const std::string& title);

}  // namespace haystack::planning
