#pragma once

#include <string>

namespace haystack::components {

/// Whether the file at `path` is safe to give to assimp 5.2 (Debian 12's) as far as its PLY
/// importer goes: true for a file assimp would not read as PLY (a .stl or .obj, or a file of
/// another extension without "ply" in its first 200 bytes) and for a PLY file it reads safely;
/// false with `error` (`path:line: ...`) for a PLY file on which assimp would hang, read or write
/// out of bounds, or allocate memory out of proportion to the file (fuzzing, tools/fuzz):
/// - lines must end with "\n" or "\r\n" (its line reader, at a lone '\r', a form feed or a NUL
///   byte, skips to the next '\n' past the end of its buffer), and "end_header" must end the
///   header (without it the importer never returns);
/// - each element is declared once, and faces and triangle strips are not both there (it sizes
///   its arrays from the first such element and fills them from all);
/// - the data must hold every instance the header declares, and every list no more values than
///   the data has (it allocates the counts read before reading the values).
bool checkPlyForAssimp(const std::string& path, std::string& error);

}  // namespace haystack::components
