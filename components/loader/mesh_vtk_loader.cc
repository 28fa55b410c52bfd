#include "components/loader/mesh_vtk_loader.h"

#include <string_view>

#include "components/loader/mesh_text_cursor.h"
#include "components/loader/vtk_legacy_reader.h"
#include "components/loader/vtk_xml_reader.h"

namespace haystack::components {

bool MeshVTKLoader::read(const std::string& path, MeshData& out, std::string& error) const {
  return readVtkFile(path, out, error);
}

bool readVtkFile(const std::string& path, MeshData& out, std::string& error) {
  std::string content;
  if (!readWholeFile(path, content, error)) return false;
  std::string_view text(content);
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark
  std::string_view start = text;
  while (!start.empty() && (start.front() == ' ' || start.front() == '\t' ||
                            start.front() == '\r' || start.front() == '\n'))
    start.remove_prefix(1);
  try {
    if (start.substr(0, 5) == "# vtk") {
      readVtkLegacy(text, path, out);
    } else if (!start.empty() && start.front() == '<') {
      readVtkXml(text, path, out);
    } else {
      error = path +
              ":1: not a VTK file: expected \"# vtk DataFile Version x.x\" (legacy .vtk) or an "
              "XML <VTKFile> (.vtu, .vtp)";
      return false;
    }
  } catch (const MeshFileError& e) {
    error = e.what();
    return false;
  }
  return true;
}

}  // namespace haystack::components
