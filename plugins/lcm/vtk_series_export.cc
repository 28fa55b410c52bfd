#include "plugins/lcm/vtk_series_export.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "components/io/vtu_file.h"
#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"

namespace haystack::lcmio {

std::string fileStem(const std::string& path) {
  std::string stem;
  for (char c : path) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.';
    if (plain)
      stem += c;
    else if (!stem.empty() && stem.back() != '_')
      stem += '_';
  }
  while (!stem.empty() && stem.back() == '_') stem.pop_back();
  return stem.empty() ? "surface" : stem;
}

VtkSeriesExport::VtkSeriesExport(std::string dir) : dir_(std::move(dir)) {
  std::error_code failed;
  std::filesystem::create_directories(dir_, failed);
  if (failed) throw std::runtime_error("cannot create \"" + dir_ + "\": " + failed.message());
}

void VtkSeriesExport::write(const std::string& stem, double time, const std::vector<double>& xyz,
                            const std::vector<std::int64_t>& connectivity, std::uint8_t cell_type,
                            std::size_t cell_points, const std::string& comment) {
  Series& s = series_[stem];
  s.stem = stem;
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%05zu.vtu", s.files.size());
  const std::string file = stem + suffix;
  components::VtkCells cells;
  cells.connectivity = connectivity;
  const std::size_t count = cell_points > 0 ? connectivity.size() / cell_points : 0;
  for (std::size_t c = 0; c < count; ++c) {
    cells.offsets.push_back(static_cast<std::int64_t>((c + 1) * cell_points));
    cells.types.push_back(cell_type);
  }
  const std::string path = (std::filesystem::path(dir_) / file).string();
  if (!components::writeVtuFile(path, comment, xyz, cells, {}, true))
    throw std::runtime_error("cannot write \"" + path + "\"");
  s.files.emplace_back(time, file);
}

void VtkSeriesExport::add(const std::string& channel, const void* data, std::size_t size) {
  const MessageType type = messageType(data, size);
  std::string problem;
  if (type == MessageType::kNeedleState) {
    auto m = decodeMessage<haystack_msgs::needle_state_t>(type, data, size, problem);
    if (!m) return;
    std::vector<double> xyz;
    std::vector<std::int64_t> line;
    for (const auto& p : m->position) {
      line.push_back(static_cast<std::int64_t>(xyz.size() / 3));
      xyz.insert(xyz.end(), p.begin(), p.end());
    }
    char comment[160];
    std::snprintf(comment, sizeof(comment), "%s t=%.6f s step %lld depth %.6f m %s",
                  channel.c_str(), m->time, static_cast<long long>(m->step), m->depth,
                  m->status_name.c_str());
    write("needle", m->time, xyz, line, /*VTK_POLY_LINE*/ 4, line.size(), comment);
  } else if (type == MessageType::kSurfaceInit) {
    auto m = decodeMessage<haystack_msgs::surface_init_t>(type, data, size, problem);
    if (!m) return;
    for (const auto& t : m->triangles)
      for (std::int32_t v : t)
        if (v < 0 || v >= m->num_vertices) {
          ++bad_inits_;  // a triangle naming a vertex it does not have: not a mesh
          return;
        }
    SurfaceMesh& s = surfaces_[m->name];
    s.vertices = m->num_vertices;
    s.xyz.clear();
    for (const auto& p : m->position) s.xyz.insert(s.xyz.end(), p.begin(), p.end());
    s.triangles.clear();
    for (const auto& t : m->triangles) s.triangles.insert(s.triangles.end(), t.begin(), t.end());
  } else if (type == MessageType::kSurfaceUpdate) {
    auto m = decodeMessage<haystack_msgs::surface_update_t>(type, data, size, problem);
    if (!m) return;
    const auto known = surfaces_.find(m->name);
    if (known == surfaces_.end() || known->second.vertices != m->num_vertices ||
        m->num_values != 3 * m->num_vertices) {
      ++skipped_updates_;
      return;
    }
    const std::vector<double> xyz(m->position.begin(), m->position.end());
    write(fileStem(m->name), m->time, xyz, known->second.triangles, /*VTK_TRIANGLE*/ 5, 3,
          m->name + " t=" + std::to_string(m->time) + " s");
  } else if (type == MessageType::kPlanProgress) {
    auto m = decodeMessage<haystack_msgs::plan_progress_t>(type, data, size, problem);
    if (!m || !m->has_candidate || m->candidate.needle.empty()) return;
    std::vector<double> xyz;
    std::vector<std::int64_t> line;
    for (const auto& p : m->candidate.needle) {
      line.push_back(static_cast<std::int64_t>(xyz.size() / 3));
      xyz.insert(xyz.end(), p.begin(), p.end());
    }
    // Candidates have no common clock: their rank is their time step in the series.
    write("plan_candidates", m->candidate.index, xyz, line, 4, line.size(),
          m->method + " candidate " + std::to_string(m->candidate.index) + ": " +
              m->candidate.outcome);
  }
}

int VtkSeriesExport::finish() {
  for (const auto& [name, s] : surfaces_) {
    const std::string stem = fileStem(name);
    if (series_.count(stem)) continue;
    write(stem, 0.0, s.xyz, s.triangles, 5, 3, name + " (as initialised)");
  }
  int files = 0;
  for (const auto& [stem, s] : series_) {
    const std::string path = (std::filesystem::path(dir_) / (stem + ".pvd")).string();
    if (!components::writePvdFile(path, s.files))
      throw std::runtime_error("cannot write \"" + path + "\"");
    files += static_cast<int>(s.files.size());
  }
  return files;
}

}  // namespace haystack::lcmio
