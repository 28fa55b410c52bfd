#include "tools/mesh/rib_mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tools/mesh/mesh_generator.h"

namespace haystack::tools::mesh {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw RibError(message);
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

}  // namespace

Vec3 ribCentre(const RibRequest& r, int k, double x) {
  const double centre_radius = r.slab.outer_radius - r.slab.thickness / 2;
  const double u = x / r.half_length;
  const double theta = std::asin(r.first_y / centre_radius) + k * r.spacing / centre_radius -
                       r.droop / centre_radius * u * u;
  return {x, centre_radius * std::sin(theta),
          centre_radius * std::cos(theta) - r.slab.outer_radius};
}

SurfaceMesh generateRibs(const RibRequest& r) {
  const double outer = r.slab.outer_radius;
  const double thickness = r.slab.thickness;
  const double centre_radius = outer - thickness / 2;          // R, m
  const double half_arc_angle = r.slab.outer_arc / 2 / outer;  // the slab's ±y sides
  require(r.count >= 1, "--count must be at least 1");
  require(r.radius > 0 && r.radius < thickness / 2, "--radius must be in (0, " +
                                                        number(thickness / 2) +
                                                        ") m, to stay inside the wall's thickness");
  require(r.spacing > 2 * r.radius, "--spacing must exceed the ribs' diameter");
  require(r.half_length > 0 && r.half_length <= r.slab.length / 2,
          "--length must be in (0, " + number(r.slab.length) + "] m (the wall's length)");
  require(r.droop >= 0, "--droop must be >= 0 m");
  require(r.around >= 3 && r.step > 0, "the sections need >= 3 vertices and a step > 0");
  require(std::abs(r.first_y) < centre_radius, "--first-y is outside the wall");
  const double first_angle = std::asin(r.first_y / centre_radius);
  const double step_angle = r.spacing / centre_radius;
  const double droop_angle = r.droop / centre_radius;
  const double section_angle =
      r.radius / (centre_radius - r.radius);  // half-width, seen from the axis
  const double highest = first_angle + (r.count - 1) * step_angle + section_angle;
  const double lowest = first_angle - droop_angle - section_angle;
  require(highest <= half_arc_angle && lowest >= -half_arc_angle,
          "the ribs leave the wall through its side (angles " + number(lowest) + " to " +
              number(highest) + " rad, the wall spans ±" + number(half_arc_angle) + ")");

  // Sections at most `step` apart (28 cm / 1 cm: 28 intervals, not 29 for a rounding error).
  const int sections = std::max(1, int(std::ceil(2 * r.half_length / r.step - 1e-9))) + 1;
  SurfaceMesh mesh;
  for (int k = 0; k < r.count; ++k) {
    const std::size_t base = mesh.points.size();
    const double middle_angle = first_angle + k * step_angle;
    auto vertex = [&](int j, int i) { return base + std::size_t(j) * r.around + i % r.around; };
    for (int j = 0; j < sections; ++j) {
      const double x = -r.half_length + 2 * r.half_length * j / (sections - 1);
      const double u = x / r.half_length;
      const double theta = middle_angle - droop_angle * u * u;
      const double dtheta = -2 * droop_angle * u / r.half_length;  // dθ/dx
      const Eigen::Vector3d centre(x, centre_radius * std::sin(theta),
                                   centre_radius * std::cos(theta) - outer);
      const Eigen::Vector3d tangent = Eigen::Vector3d(1, centre_radius * std::cos(theta) * dtheta,
                                                      -centre_radius * std::sin(theta) * dtheta)
                                          .normalized();
      const Eigen::Vector3d radial(0, std::sin(theta), std::cos(theta));  // ⟂ tangent
      const Eigen::Vector3d binormal = tangent.cross(radial);
      for (int i = 0; i < r.around; ++i) {
        const double phi = 2 * std::numbers::pi * i / r.around;
        const Eigen::Vector3d p =
            centre + r.radius * (std::cos(phi) * radial + std::sin(phi) * binormal);
        mesh.points.push_back({p.x(), p.y(), p.z()});
      }
    }
    // The tube: (a, b, c) with a→b around the section and a→c along the rib faces outwards.
    for (int j = 0; j + 1 < sections; ++j)
      for (int i = 0; i < r.around; ++i) {
        const std::size_t a = vertex(j, i), b = vertex(j, i + 1), c = vertex(j + 1, i),
                          d = vertex(j + 1, i + 1);
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({b, d, c});
      }
    // The caps: fans around the end sections' centres.
    for (int end = 0; end < 2; ++end) {
      const int j = end == 0 ? 0 : sections - 1;
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (int i = 0; i < r.around; ++i) {
        const Vec3& p = mesh.points[vertex(j, i)];
        centre += Eigen::Vector3d(p[0], p[1], p[2]);
      }
      centre /= r.around;
      const std::size_t c = mesh.points.size();
      mesh.points.push_back({centre.x(), centre.y(), centre.z()});
      for (int i = 0; i < r.around; ++i) {
        if (end == 0)
          mesh.triangles.push_back({c, vertex(j, i + 1), vertex(j, i)});
        else
          mesh.triangles.push_back({c, vertex(j, i), vertex(j, i + 1)});
      }
    }
  }
  return mesh;
}

}  // namespace haystack::tools::mesh
