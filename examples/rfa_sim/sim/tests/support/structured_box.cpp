#include "support/structured_box.hpp"

#include <algorithm>
#include <array>

namespace rfa::test {

Mesh structuredBox(int n, double length) {
  Mesh mesh;
  const int m = n + 1;
  const auto id = [m](int i, int j, int k) {
    return static_cast<std::int32_t>((k * m + j) * m + i);
  };
  for (int k = 0; k < m; ++k) {
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        for (const int c : {i, j, k}) mesh.points.push_back(length * (double(c) / n - 0.5));
        const bool boundary = i == 0 || j == 0 || k == 0 || i == n || j == n || k == n;
        mesh.pointTags.push_back(boundary ? kOuter : 0);
      }
    }
  }
  // Kuhn: each cell's 6 tets run from corner 000 to 111 along the 6 orders
  // in which x, y and z can be stepped.
  std::array<int, 3> order = {0, 1, 2};
  std::vector<std::array<int, 3>> orders;
  do orders.push_back(order);
  while (std::next_permutation(order.begin(), order.end()));
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        for (const auto& o : orders) {
          std::array<int, 3> c = {i, j, k};
          mesh.tets.push_back(id(c[0], c[1], c[2]));
          for (const int axis : o) {
            ++c[axis];
            mesh.tets.push_back(id(c[0], c[1], c[2]));
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace rfa::test
