#pragma once

#include <string>
#include <string_view>

#include "components/loader/mesh_data.h"

namespace haystack::components {

/// Reads a VTK XML file: UnstructuredGrid (.vtu) or PolyData (.vtp), one or more pieces, with
/// DataArrays in format="ascii" or format="binary" (inline base64, uncompressed, UInt32 or UInt64
/// headers, either byte order). Compressed data and format="appended" are errors.
/// Throws MeshFileError naming `label` and the line.
void readVtkXml(std::string_view text, const std::string& label, MeshData& out);

}  // namespace haystack::components
