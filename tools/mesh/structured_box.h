#pragma once

#include <array>
#include <utility>
#include <vector>

#include "framework/types.h"

namespace haystack::tools {

/// A box [0, lx] x [0, ly] x [0, lz] (m) of nx x ny x nz cubes, each split into 6 tetrahedra
/// around its main diagonal (a conforming Kuhn mesh), node (i, j, k) at index
/// (i*(ny+1)+j)*(nz+1)+k.
struct BoxMesh {
  int nx, ny, nz;
  double lx, ly, lz;
  std::vector<Vec3> points;
  std::vector<std::array<Index, 4>> tetrahedra;

  Index node(int i, int j, int k) const {
    return static_cast<Index>((i * (ny + 1) + j) * (nz + 1) + k);
  }

  BoxMesh(int nx_, int ny_, int nz_, double lx_, double ly_, double lz_)
      : nx(nx_), ny(ny_), nz(nz_), lx(lx_), ly(ly_), lz(lz_) {
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        for (int k = 0; k <= nz; ++k) points.emplace_back(lx * i / nx, ly * j / ny, lz * k / nz);
    // The six tetrahedra of a cube sharing the diagonal from corner 0 to corner 7.
    static const int kKuhn[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                    {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) {
          Index corner[8];
          for (int c = 0; c < 8; ++c)
            corner[c] = node(i + (c >> 2 & 1), j + (c >> 1 & 1), k + (c & 1));
          for (const auto& t : kKuhn) {
            std::array<Index, 4> tet{corner[t[0]], corner[t[1]], corner[t[2]], corner[t[3]]};
            // Positive orientation.
            const Vec3 a = points[tet[1]] - points[tet[0]], b = points[tet[2]] - points[tet[0]],
                       c = points[tet[3]] - points[tet[0]];
            if (a.dot(b.cross(c)) < 0) std::swap(tet[2], tet[3]);
            tetrahedra.push_back(tet);
          }
        }
  }

  /// The nodes of the face x = lx·i/nx (i = 0: a cantilever's clamp).
  std::vector<Index> face(int i) const {
    std::vector<Index> nodes;
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k) nodes.push_back(node(i, j, k));
    return nodes;
  }
};

}  // namespace haystack::tools
