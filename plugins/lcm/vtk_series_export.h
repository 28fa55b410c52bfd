#pragma once

// `haystack replay --vtk DIR` (docs/lcm.md): the needle's axis and the surfaces over time as VTK
// XML files and one ParaView series (.pvd) each, from our messages as a log holds them.

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "plugins/lcm/message_check.h"

namespace haystack::lcmio {

class VtkSeriesExport {
 public:
  /// Creates `dir` if missing; throws std::runtime_error when it cannot.
  explicit VtkSeriesExport(std::string dir);
  /// One message of the log (checked before it is decoded): needle states become needle_NNNNN.vtu
  /// (the frames' origins as a polyline, the tip-to-target distance and depth as field data),
  /// surface updates <surface>_NNNNN.vtu with the triangles of the surface's last init (updates
  /// before any init are skipped and counted), plan progress messages with a candidate
  /// plan_candidates_NNNNN.vtu (its needle's axis). Messages that are not ours or not decodable are
  /// ignored.
  void add(const std::string& channel, const void* data, std::size_t size);
  /// Writes the surfaces never updated (from their init) and every series' .pvd. Returns the
  /// number of .vtu files written.
  int finish();

  struct Series {
    std::string stem;
    std::vector<std::pair<double, std::string>> files;  // (simulated time in s, file name)
  };
  /// Series by stem: "needle", "plan_candidates", and one per surface ("Liver_dofs").
  const std::map<std::string, Series>& series() const { return series_; }
  long skippedUpdates() const { return skipped_updates_; }
  /// Surface inits refused: a triangle names a vertex the init does not have.
  long badInits() const { return bad_inits_; }

 private:
  struct SurfaceMesh {
    std::vector<double> xyz;  // the init's positions
    std::vector<std::int64_t> triangles;
    int vertices = 0;
  };
  void write(const std::string& stem, double time, const std::vector<double>& xyz,
             const std::vector<std::int64_t>& connectivity, std::uint8_t cell_type,
             std::size_t cell_points, const std::string& comment);

  std::string dir_;
  std::map<std::string, Series> series_;
  std::map<std::string, SurfaceMesh> surfaces_;  // by name
  long skipped_updates_ = 0;
  long bad_inits_ = 0;
};

/// "/Liver/dofs" → "Liver_dofs": a file name stem.
std::string fileStem(const std::string& path);

}  // namespace haystack::lcmio
