#include "components/io/vtk_exporter.h"

#include <cstdio>
#include <fstream>
#include <iomanip>

#include "framework/node.h"

namespace haystack::components {

VTKExporter::VTKExporter()
    : filename_(this, "filename", "", "", "path prefix of the files written"),
      every_(this, "exportEveryNumberOfSteps", 1, "1", "steps between two files",
             check::positiveInteger),
      edges_(this, "edges", true, "", "write the topology's edges"),
      triangles_(this, "triangles", true, "", "write the topology's triangles"),
      tetras_(this, "tetras", true, "", "write the topology's tetrahedra"),
      export_at_begin_(this, "exportAtBegin", true, "", "write the initial state too"),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)"),
      topology_(this, "topology", "topology container", "the cells (default: the node's)") {}

void VTKExporter::init() {
  if (!mstate_) mstate_.set(node()->get<BaseMechanicalState>());
  if (!mstate_) {
    error("no MechanicalObject in this node to export");
    return;
  }
  if (!topology_) topology_.set(node()->get<BaseTopology>());
  if (filename_->empty()) error(filename_, "expected a path prefix");
  reset();
}

void VTKExporter::reset() {
  steps_ = 0;
  written_ = 0;
}

void VTKExporter::onBeginStep(double time, double) {
  // The initial state, as file 0, before the first step.
  if (steps_ == 0 && written_ == 0 && *export_at_begin_ && mstate_ && !filename_->empty())
    write(0, time);
}

void VTKExporter::onEndStep(double time, double) {
  if (!mstate_ || filename_->empty()) return;
  ++steps_;
  if (steps_ % *every_ == 0) write(++written_, time);
}

std::string VTKExporter::write(int index, double time) {
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%05d.vtk", index);
  const std::string path = *filename_ + suffix;
  std::ofstream out(path);
  if (!out) {
    error(filename_, "cannot write \"" + path + "\"");
    return "";
  }
  const auto points = mstate_->points();
  out << "# vtk DataFile Version 3.0\n"
      << mstate_->path() << " t=" << time << "\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << points.size() << " double\n" << std::setprecision(17);
  for (const auto& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  std::size_t cells = 0, size = 0;
  const bool with_edges = topology_ && *edges_;
  const bool with_triangles = topology_ && *triangles_;
  const bool with_tetras = topology_ && *tetras_;
  if (with_edges) cells += topology_->edges().size(), size += 3 * topology_->edges().size();
  if (with_triangles)
    cells += topology_->triangles().size(), size += 4 * topology_->triangles().size();
  if (with_tetras)
    cells += topology_->tetrahedra().size(), size += 5 * topology_->tetrahedra().size();
  if (cells == 0) {
    // Points only: one VTK_VERTEX per point, so ParaView shows them.
    out << "CELLS " << points.size() << ' ' << 2 * points.size() << '\n';
    for (std::size_t i = 0; i < points.size(); ++i) out << "1 " << i << '\n';
    out << "CELL_TYPES " << points.size() << '\n';
    for (std::size_t i = 0; i < points.size(); ++i) out << "1\n";
  } else {
    out << "CELLS " << cells << ' ' << size << '\n';
    if (with_edges)
      for (const auto& e : topology_->edges()) out << "2 " << e[0] << ' ' << e[1] << '\n';
    if (with_triangles)
      for (const auto& t : topology_->triangles())
        out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    if (with_tetras)
      for (const auto& t : topology_->tetrahedra())
        out << "4 " << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
    out << "CELL_TYPES " << cells << '\n';
    if (with_edges)
      for (std::size_t i = 0; i < topology_->edges().size(); ++i) out << "3\n";
    if (with_triangles)
      for (std::size_t i = 0; i < topology_->triangles().size(); ++i) out << "5\n";
    if (with_tetras)
      for (std::size_t i = 0; i < topology_->tetrahedra().size(); ++i) out << "10\n";
  }
  if (mstate_->derivDim() == 3) {
    const auto v = mstate_->deriv(DerivVec::kVelocity);
    out << "POINT_DATA " << points.size() << "\nVECTORS velocity double\n";
    for (std::size_t i = 0; i < points.size(); ++i)
      out << v[3 * i] << ' ' << v[3 * i + 1] << ' ' << v[3 * i + 2] << '\n';
  }
  if (!out) {
    error(filename_, "failed writing \"" + path + "\"");
    return "";
  }
  return path;
}

}  // namespace haystack::components
