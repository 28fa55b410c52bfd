#pragma once

// `haystack phantom`'s output: per patient the meshes (Gmsh), per dataset the tumour, a scene of
// the form of scenes/insertion/needle_wall_liver.scn and a dataset.json.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>

#include "tools/phantom/anatomy.h"

namespace haystack::tools::phantom {

struct PhantomOptions {
  std::string out;                     // the output folder, which must exist
  std::size_t wall_elements = 25000;   // tetrahedra wanted in the abdominal wall, > 0
  std::size_t liver_elements = 15000;  // and in the liver, > 0
};

struct PhantomError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Meshes and writes patient `anatomy` under `options.out`:
///   patientN/abdominal_wall.msh  the wall's tetrahedra (MSH 2.2, m)
///   patientN/skin.msh            the wall's outer surface (open at its sides)
///   patientN/liver.msh, liver_surface.msh
///   patientN/ribs.msh, portal_vein.msh, hepatic_veins.msh, vena_cava.msh  (closed surfaces)
///   patientN/patient.json        parameters, fixed regions, mesh statistics
///   DSk/tumour.msh, DSk/DSk.scn, DSk/dataset.json    for its three datasets k
///   needle_guide.urdf            the needle guide the scenes name (../needle_guide.urdf)
/// and prints each volume mesh's size and element quality to `log`. Throws PhantomError (a
/// mesh with inverted tetrahedra or an open boundary, a file that cannot be written).
void writePatient(const Anatomy& anatomy, const PhantomOptions& options, std::ostream& log);

}  // namespace haystack::tools::phantom
