#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "components/io/vtu_file.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// What the VTK exporters (VTKExporter, VTUExporter) share, with SOFA's VTKExporter attributes:
/// the points (`position` when given, else the node's mechanical object) with the cells of the
/// node's topology that are asked for (edges, triangles, quads, tetras, hexas), and the fields
/// named in `pointsDataFields` / `cellsDataFields` ("object.field" or "name=object.field", the
/// object found from this node as links are) as point or cell data: one value per point (cell),
/// or 2..9 per point (e.g. a Vec3d vector: 3). A file is written every
/// `exportEveryNumberOfSteps` steps (0: none), at the start with `exportAtBegin`, and when the
/// scene is destroyed (the end of `haystack run`) with `exportAtEnd`.
///
/// State: the steps counted and the files written (their numbers). Restoring a state touches no
/// file: the restored run writes its files under the same numbers as the run that saved it, so
/// the files it rewrites are what that run wrote; those numbered after where it stops stay on
/// disk from the longer run (a .pvd lists only the restored run's, see VTUExporter).
class MeshExporter : public Component {
 public:
  using Cells = VtkCells;
  /// The defaults of the attributes that differ between the exporters.
  struct Defaults {
    int every = 1;
    bool edges = true, triangles = true, tetras = true, at_begin = true;
    /// Files numbered in the order written (SOFA's VTKExporter: 0, 1, 2 ...) rather than by
    /// export step (0 the initial state, k after k · every steps).
    bool numbered_in_order = false;
  };

  void init() override;
  void bwdInit() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;
  /// Writes the last file when `exportAtEnd` asks for it (the end of the run, or the scene
  /// being destroyed), once.
  void cleanup() override;
  /// Writes the current state as file number `index` at `time` (s); returns the path written,
  /// "" on failure (reported).
  virtual std::string write(int index, double time) = 0;

 protected:
  MeshExporter(const std::string& filename_help, const Defaults& defaults);
  /// Clears what a derived exporter keeps of the files written (init()).
  virtual void clearWritten() {}

  /// The points to write (m).
  std::vector<Vec3> points() const;
  /// The cells asked for, for `points` points (1 vertex per point when there is none to write,
  /// so that ParaView shows the points).
  Cells cells(std::size_t points) const;
  /// The point data and the cell data named by pointsDataFields / cellsDataFields, for `count`
  /// points or cells; a field whose size is not a multiple of `count` is reported once and
  /// left out.
  std::vector<VtkPointArray> pointData(std::size_t count) const;
  std::vector<VtkPointArray> cellData(std::size_t count) const;

  Data<std::string> filename_;
  Link<BaseMechanicalState> mstate_;

 private:
  /// A field written as point or cell data.
  struct Field {
    std::string name;
    const BaseData* data = nullptr;
    /// For a mechanical object's state vectors (its fields hold only the initial values): the
    /// state and which vector ("position", "velocity", "rest_position", "force").
    const BaseMechanicalState* state = nullptr;
    std::string vector;
  };
  /// Finds the fields of `spec` ("object.field" or "name=object.field"); reports on `spec`.
  bool findFields(const Data<std::vector<std::string>>& spec, std::vector<Field>& out);
  std::vector<VtkPointArray> dataArrays(const std::vector<Field>& fields, std::size_t count,
                                        const char* kind) const;

  Data<std::vector<Vec3>> position_;
  Data<int> every_;
  Data<bool> edges_;
  Data<bool> triangles_;
  Data<bool> quads_;
  Data<bool> tetras_;
  Data<bool> hexas_;
  Data<std::vector<std::string>> points_data_fields_;
  Data<std::vector<std::string>> cells_data_fields_;
  Data<bool> export_at_begin_;
  Data<bool> export_at_end_;
  Link<BaseTopology> topology_;
  bool numbered_in_order_ = false;
  std::vector<Field> point_fields_, cell_fields_;
  mutable std::vector<std::string> reported_;  // fields already reported (diagnostics only)
  int steps_ = 0;
  int written_ = 0;
  double last_time_ = 0;
  bool ready_ = false;       // init() found what it needs
  bool cleaned_up_ = false;  // the file at the end was written (cleanup() runs once)
};

}  // namespace haystack::components
