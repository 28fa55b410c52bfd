#pragma once

#include <string>

#include "components/io/mesh_exporter.h"

namespace haystack::components {

/// SOFA's VTKExporter, with its defaults (edges only, no periodic export unless
/// `exportEveryNumberOfSteps` is set) and its file names: with `XMLformat` (the default) VTK XML
/// UnstructuredGrid files, "<filename><k>.vtu" (a trailing ".vtu" of the filename kept last:
/// "out.vtu" → "out0.vtu"); without, legacy ASCII files "<base>_<k>.vtk" (or .vtu) from a
/// filename ending in .vtk (.vtu); k counts the files written from 0. With `overwrite`, one file
/// rewritten each time: "<filename>.vtu", or the filename itself. Points in double precision.
/// Point data: the velocity of a Vec3d state (legacy format), the fields of pointsDataFields.
/// Differs from SOFA on purpose: a legacy file whose filename has no extension is named .vtk
/// (SOFA names it .vtu, which ParaView then reads as XML).
class VTKExporter : public MeshExporter {
 public:
  VTKExporter();
  std::string write(int index, double time) override;
  /// The path of file number `index`.
  std::string fileName(int index) const;

 private:
  std::string writeLegacy(const std::string& path, double time);
  std::string writeXml(const std::string& path, double time);

  Data<bool> xml_format_;
  Data<bool> overwrite_;
};

}  // namespace haystack::components
