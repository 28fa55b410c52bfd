#pragma once

#include <array>
#include <vector>

#include "framework/types.h"

namespace haystack::testing {

/// A box [0, nx h] x [0, ny h] x [0, nz h] of (nx+1)(ny+1)(nz+1) nodes, h metres apart, each cube
/// cut into 6 tetrahedra (Kuhn's subdivision, conforming across cubes).
struct TetBlock {
  std::vector<Vec3> points;
  std::vector<Tetrahedron> tetrahedra;

  TetBlock(int nx, int ny, int nz, double h) {
    auto id = [&](int i, int j, int k) {
      return static_cast<Index>((i * (ny + 1) + j) * (nz + 1) + k);
    };
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= ny; ++j)
        for (int k = 0; k <= nz; ++k) points.emplace_back(h * i, h * j, h * k);
    static const int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                    {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k)
          for (const auto& p : kPerm) {
            std::array<int, 3> c{i, j, k};
            Tetrahedron t;
            t[0] = id(c[0], c[1], c[2]);
            for (int s = 0; s < 3; ++s) {
              ++c[p[s]];
              t[s + 1] = id(c[0], c[1], c[2]);
            }
            tetrahedra.push_back(t);
          }
  }
};

}  // namespace haystack::testing
