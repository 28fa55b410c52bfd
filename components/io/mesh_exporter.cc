#include "components/io/mesh_exporter.h"

#include <algorithm>
#include <sstream>

#include "components/topology/topology_container.h"
#include "framework/node.h"

namespace haystack::components {

MeshExporter::MeshExporter(const std::string& filename_help, const Defaults& defaults)
    : filename_(this, "filename", "", "", filename_help),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)"),
      position_(this, "position", {}, "m",
                "the points to write (default: the mechanical object's positions)"),
      every_(this, "exportEveryNumberOfSteps", defaults.every, "1",
             "steps between two files (0: none but those at the start and the end)",
             check::nonNegativeInteger),
      edges_(this, "edges", defaults.edges, "", "write the topology's edges"),
      triangles_(this, "triangles", defaults.triangles, "", "write the topology's triangles"),
      quads_(this, "quads", false, "", "write the topology's quads"),
      tetras_(this, "tetras", defaults.tetras, "", "write the topology's tetrahedra"),
      hexas_(this, "hexas", false, "", "write the topology's hexahedra"),
      points_data_fields_(this, "pointsDataFields", {}, "",
                          "fields written as point data: \"object.field\" or "
                          "\"name=object.field\" (e.g. mecha.velocity)"),
      cells_data_fields_(this, "cellsDataFields", {}, "",
                         "fields written as cell data, as pointsDataFields"),
      export_at_begin_(this, "exportAtBegin", defaults.at_begin, "", "write the initial state too"),
      export_at_end_(this, "exportAtEnd", false, "",
                     "write the last state when the scene is destroyed (the end of the run)"),
      topology_(this, "topology", "topology container", "the cells (default: the node's)"),
      numbered_in_order_(defaults.numbered_in_order) {}

void MeshExporter::init() {
  ready_ = false;
  if (!mstate_) mstate_.set(node()->get<BaseMechanicalState>());
  if (!mstate_ && position_->empty()) {
    error("no MechanicalObject in this node to export (and no 'position' given)");
    return;
  }
  if (!topology_) topology_.set(node()->get<BaseTopology>());
  if (filename_->empty()) {
    error(filename_, "expected a file name");
    return;
  }
  steps_ = 0;
  written_ = 0;
  last_time_ = node()->time();
  cleaned_up_ = false;
  clearWritten();
  ready_ = true;
}

void MeshExporter::bwdInit() {
  // After every init(): the objects named may come later in the scene.
  point_fields_.clear();
  cell_fields_.clear();
  if (!findFields(points_data_fields_, point_fields_) ||
      !findFields(cells_data_fields_, cell_fields_))
    ready_ = false;
}

bool MeshExporter::findFields(const Data<std::vector<std::string>>& spec, std::vector<Field>& out) {
  bool ok = true;
  for (std::string text : *spec) {
    std::string name;
    if (const auto eq = text.find('='); eq != std::string::npos) {
      name = text.substr(0, eq);
      text = text.substr(eq + 1);
    }
    if (!text.empty() && text[0] == '@') text = text.substr(1);
    const auto dot = text.find_last_of('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
      error(spec, "expected \"object.field\" or \"name=object.field\", got \"" + text + "\"");
      ok = false;
      continue;
    }
    const std::string object = text.substr(0, dot), field = text.substr(dot + 1);
    const Component* target = node()->findComponent(object, this);
    if (!target) {
      error(spec, "no component \"" + object + "\" (in \"" + text + "\")");
      ok = false;
      continue;
    }
    Field f{name.empty() ? field : name, target->findField(field), nullptr, ""};
    // A mechanical object's state vectors are read as they are at the time of writing.
    if (const auto* state = dynamic_cast<const BaseMechanicalState*>(target))
      for (const char* vector : {"position", "velocity", "rest_position", "force"})
        if (field == vector || (f.data && f.data == target->findField(vector))) {
          f.state = state;
          f.vector = vector;
        }
    if (!f.data && !f.state) {
      error(spec, target->describe() + " has no field '" + field + "'");
      ok = false;
      continue;
    }
    out.push_back(std::move(f));
  }
  return ok;
}

void MeshExporter::saveState(StateArchive& out) const {
  out.save(steps_);
  out.save(written_);
  out.save(last_time_);
}

void MeshExporter::restoreState(const StateArchive& in) {
  in.restore(steps_);
  in.restore(written_);
  in.restore(last_time_);
}

void MeshExporter::onBeginStep(double time, double) {
  // The initial state, as file 0, before the first step.
  if (steps_ == 0 && ready_ && *export_at_begin_) {
    write(0, time);
    if (numbered_in_order_) written_ = 1;
  }
}

void MeshExporter::onEndStep(double time, double) {
  if (!ready_) return;
  ++steps_;
  last_time_ = time;
  if (*every_ > 0 && steps_ % *every_ == 0) {
    if (numbered_in_order_)
      write(written_++, time);
    else
      write(++written_, time);
  }
}

void MeshExporter::cleanup() {
  if (!ready_ || !*export_at_end_ || cleaned_up_) return;
  cleaned_up_ = true;
  write(numbered_in_order_ ? written_++ : ++written_, last_time_);
}

std::vector<Vec3> MeshExporter::points() const {
  if (!position_->empty()) return *position_;
  return mstate_ ? mstate_->points() : std::vector<Vec3>{};
}

MeshExporter::Cells MeshExporter::cells(std::size_t points) const {
  Cells c;
  auto add = [&c](const auto& cells, std::uint8_t type) {
    for (const auto& cell : cells) {
      for (const auto v : cell) c.connectivity.push_back(static_cast<std::int64_t>(v));
      c.offsets.push_back(static_cast<std::int64_t>(c.connectivity.size()));
      c.types.push_back(type);
    }
  };
  if (topology_ && *edges_) add(topology_->edges(), 3);          // VTK_LINE
  if (topology_ && *triangles_) add(topology_->triangles(), 5);  // VTK_TRIANGLE
  if (topology_ && *quads_) add(topology_->quads(), 9);          // VTK_QUAD
  if (topology_ && *tetras_) add(topology_->tetrahedra(), 10);   // VTK_TETRA
  if (topology_ && *hexas_)
    if (const auto* container = dynamic_cast<const TopologyContainer*>(topology_.get()))
      add(container->hexahedra(), 12);  // VTK_HEXAHEDRON
  if (c.types.empty()) {
    for (std::size_t i = 0; i < points; ++i) {
      c.connectivity.push_back(static_cast<std::int64_t>(i));
      c.offsets.push_back(static_cast<std::int64_t>(i + 1));
      c.types.push_back(1);  // VTK_VERTEX
    }
  }
  return c;
}

std::vector<VtkPointArray> MeshExporter::pointData(std::size_t count) const {
  return dataArrays(point_fields_, count, "point");
}

std::vector<VtkPointArray> MeshExporter::cellData(std::size_t count) const {
  return dataArrays(cell_fields_, count, "cell");
}

std::vector<VtkPointArray> MeshExporter::dataArrays(const std::vector<Field>& fields,
                                                    std::size_t count, const char* kind) const {
  std::vector<VtkPointArray> arrays;
  for (const Field& f : fields) {
    // The field's values as it prints them: numbers, `components` per point or cell.
    std::string printed;
    if (!f.state)
      printed = f.data->print();
    else if (f.vector == "position")
      printed = f.state->printPosition(17);
    else if (f.vector == "velocity")
      printed = f.state->printVelocity(17);
    else if (f.vector == "rest_position")
      printed = f.state->printRestPosition(17);
    else {
      std::ostringstream forces;
      forces.precision(17);
      for (const double v : f.state->deriv(DerivVec::kForce)) forces << v << ' ';
      printed = forces.str();
    }
    std::istringstream text(printed);
    VtkPointArray array{f.name, 1, {}};
    for (double v; text >> v;) array.values.push_back(v);
    const bool fits = count > 0 && !array.values.empty() && array.values.size() % count == 0 &&
                      array.values.size() / count <= 9 && text.eof();
    if (!fits) {
      const std::string key = std::string(kind) + ":" + f.name;
      if (std::find(reported_.begin(), reported_.end(), key) == reported_.end()) {
        reported_.push_back(key);
        warning("'" + f.name + "' (" + (f.state ? f.state->path() : f.data->owner()->path()) +
                ") has " + std::to_string(array.values.size()) + " numbers, not 1 to 9 per " +
                kind + " for " + std::to_string(count) + " " + kind + "s: not written");
      }
      continue;
    }
    array.components = static_cast<int>(array.values.size() / count);
    arrays.push_back(std::move(array));
  }
  return arrays;
}

}  // namespace haystack::components
