#include "components/topology/mesh_topology.h"

#include "components/loader/mesh_file.h"

namespace haystack::components {

MeshTopology::MeshTopology() {
  addFieldAlias(&position_, "points");
  addFieldAlias(&edges_, "lines");
  addFieldAlias(&tetrahedra_, "tetras");
  addFieldAlias(&hexahedra_, "hexas");
  Fields fields;
  fields.position = &position_;
  fields.edges = &edges_;
  fields.triangles = &triangles_;
  fields.quads = &quads_;
  fields.tetrahedra = &tetrahedra_;
  fields.hexahedra = &hexahedra_;
  setFields(fields);
}

void MeshTopology::init() {
  if (!filename_->empty() && !readFile()) return;
  TopologyContainer::init();
}

bool MeshTopology::readFile() {
  // What the scene gave besides the file would be overwritten: refused (at the first init; later
  // ones read the file again into the fields it filled).
  if (read_file_.empty())
    for (const BaseData* field : std::initializer_list<const BaseData*>{
             &position_, &edges_, &triangles_, &quads_, &tetrahedra_, &hexahedra_})
      if (field->isSet()) {
        error(filename_, "give either a mesh file or '" + field->name() +
                             "' (and the other arrays), not both");
        return false;
      }
  const std::string path = findInputFile(filename_, "mesh");
  if (path.empty()) return false;
  std::string supported;
  const MeshReader reader = meshReaderFor(path, supported);
  if (!reader) {
    error(filename_, "cannot tell the format of \"" + *filename_ + "\" from its extension (" +
                         supported + ")");
    return false;
  }
  std::string problem;
  const auto mesh = readMeshShared(node(), path, "topology", reader, problem);
  if (!mesh) {
    error(filename_, problem);
    return false;
  }
  // Shared with the cached mesh, as the loaders' outputs are.
  position_.setShared(shareMember(mesh, mesh->positions));
  edges_.setShared(shareMember(mesh, mesh->edges));
  triangles_.setShared(shareMember(mesh, mesh->triangles));
  quads_.setShared(shareMember(mesh, mesh->quads));
  tetrahedra_.setShared(shareMember(mesh, mesh->tetrahedra));
  hexahedra_.setShared(shareMember(mesh, mesh->hexahedra));
  read_file_ = path;
  return true;
}

}  // namespace haystack::components
