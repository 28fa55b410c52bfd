#include "components/io/mesh_exporter.h"

#include "framework/node.h"

namespace haystack::components {

MeshExporter::MeshExporter(const std::string& filename_help)
    : filename_(this, "filename", "", "", filename_help),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)"),
      every_(this, "exportEveryNumberOfSteps", 1, "1", "steps between two files",
             check::positiveInteger),
      edges_(this, "edges", true, "", "write the topology's edges"),
      triangles_(this, "triangles", true, "", "write the topology's triangles"),
      tetras_(this, "tetras", true, "", "write the topology's tetrahedra"),
      export_at_begin_(this, "exportAtBegin", true, "", "write the initial state too"),
      topology_(this, "topology", "topology container", "the cells (default: the node's)") {}

void MeshExporter::init() {
  if (!mstate_) mstate_.set(node()->get<BaseMechanicalState>());
  if (!mstate_) {
    error("no MechanicalObject in this node to export");
    return;
  }
  if (!topology_) topology_.set(node()->get<BaseTopology>());
  if (filename_->empty()) error(filename_, "expected a path prefix");
  steps_ = 0;
  written_ = 0;
  clearWritten();
}

void MeshExporter::saveState(StateArchive& out) const {
  out.save(steps_);
  out.save(written_);
}

void MeshExporter::restoreState(const StateArchive& in) {
  in.restore(steps_);
  in.restore(written_);
}

void MeshExporter::onBeginStep(double time, double) {
  // The initial state, as file 0, before the first step.
  if (steps_ == 0 && *export_at_begin_ && mstate_ && !filename_->empty()) write(0, time);
}

void MeshExporter::onEndStep(double time, double) {
  if (!mstate_ || filename_->empty()) return;
  ++steps_;
  if (steps_ % *every_ == 0) write(++written_, time);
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
  if (topology_ && *tetras_) add(topology_->tetrahedra(), 10);   // VTK_TETRA
  if (c.types.empty()) {
    for (std::size_t i = 0; i < points; ++i) {
      c.connectivity.push_back(static_cast<std::int64_t>(i));
      c.offsets.push_back(static_cast<std::int64_t>(i + 1));
      c.types.push_back(1);  // VTK_VERTEX
    }
  }
  return c;
}

}  // namespace haystack::components
