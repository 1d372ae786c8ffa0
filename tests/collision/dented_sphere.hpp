#pragma once
// A non-convex test shape of any size, made here rather than shipped: a UV sphere of radius
// 10 cm with five Gaussian dents up to 2 cm deep, nu segments around z and nv from pole to
// pole (2 nu (nv − 1) triangles, closed, wound outward). Written as a binary STL for the
// command-line tests, built in memory for the unit tests.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "collision/mesh.hpp"

namespace nsq::test {

inline double dented_radius(const Eigen::Vector3d& direction) {
  struct Dent {
    Eigen::Vector3d axis;
    double depth;  // m
  };
  static const Dent dents[] = {{{1, 0, 0}, 0.020},
                               {{0, 1, 0}, 0.020},
                               {{0, 0, 1}, 0.015},
                               {{-0.6, -0.6, 0.5}, 0.020},
                               {{0.3, -0.8, -0.5}, 0.018}};
  double r = 0.1;
  for (const Dent& dent : dents) {
    const double angle = std::acos(std::clamp(dent.axis.normalized().dot(direction), -1.0, 1.0));
    r -= dent.depth * std::exp(-std::pow(angle / 0.35, 2));
  }
  return r;
}

inline collision::TriangleMesh dented_sphere(int nu, int nv) {
  collision::TriangleMesh mesh;
  mesh.source = "dented sphere " + std::to_string(nu) + "x" + std::to_string(nv);
  const auto add = [&](const Eigen::Vector3d& d) { mesh.vertices.push_back(dented_radius(d) * d); };
  add(-Eigen::Vector3d::UnitZ());
  for (int j = 1; j < nv; ++j) {
    const double theta = M_PI * j / nv - M_PI / 2;
    for (int i = 0; i < nu; ++i) {
      const double phi = 2 * M_PI * i / nu;
      add({std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta)});
    }
  }
  add(Eigen::Vector3d::UnitZ());
  const int top = static_cast<int>(mesh.vertices.size()) - 1, last_ring = 1 + (nv - 2) * nu;
  for (int i = 0; i < nu; ++i) {
    mesh.triangles.emplace_back(0, 1 + (i + 1) % nu, 1 + i);
    mesh.triangles.emplace_back(top, last_ring + i, last_ring + (i + 1) % nu);
  }
  for (int j = 0; j + 2 < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int a = 1 + j * nu + i, b = 1 + j * nu + (i + 1) % nu;
      mesh.triangles.emplace_back(a, b, b + nu);
      mesh.triangles.emplace_back(a, b + nu, a + nu);
    }
  }
  return mesh;
}

/// Writes `mesh` as a binary STL (single precision, as the format stores it).
inline void write_binary_stl(const collision::TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const char header[80] = "nsq test mesh: dented sphere";
  out.write(header, 80);
  const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
    float values[12];
    for (int k = 0; k < 3; ++k)
      values[k] = static_cast<float>(n[k]);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        values[3 + 3 * v + k] = static_cast<float>(mesh.vertices[t[v]][k]);
    out.write(reinterpret_cast<const char*>(values), sizeof values);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

}  // namespace nsq::test
