// nsq_hull_compare: the project's convex hull (collision/convex_hull, Quickhull) against Qhull
// (libqhull_r, "Qt" triangulated output) on large point sets and on degenerate and nearly flat
// input: time, hull vertices, or the error each reports. README, "Obstacle meshes".

#include <libqhull_r/qhull_ra.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "collision/convex_hull.hpp"
#include "dented_sphere.hpp"

namespace {

using nsq::collision::ConvexHull;
using nsq::collision::DegenerateHullError;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string ours(const std::vector<Eigen::Vector3d>& points, double& seconds) {
  const double start = now();
  try {
    const ConvexHull hull = nsq::collision::convex_hull(points);
    seconds = now() - start;
    return std::to_string(hull.vertices.size()) + " vertices";
  } catch (const DegenerateHullError& e) {
    seconds = now() - start;
    return std::string("refused: ") + e.what();
  }
}

std::string qhull(const std::vector<Eigen::Vector3d>& points, double& seconds) {
  std::vector<double> coordinates;
  for (const Eigen::Vector3d& p : points)
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  qhT context;
  qhT* qh = &context;
  const double start = now();
  QHULL_LIB_CHECK
  qh_zero(qh, nullptr);
  char options[] = "qhull Qt";
  FILE* quiet = std::fopen("/dev/null", "w");
  const int code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False,
                                options, nullptr, quiet);
  seconds = now() - start;
  const std::string result =
      code == 0 ? std::to_string(qh->num_vertices) + " vertices" : "error " + std::to_string(code);
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(quiet);
  return result;
}

}  // namespace

int main() {
  std::mt19937 rng{42};
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(-0.05, 0.05);
  struct Case {
    std::string name;
    std::vector<Eigen::Vector3d> points;
  };
  std::vector<Case> cases;
  Case sphere{"100k points on a sphere", {}};
  for (int i = 0; i < 100000; ++i)
    sphere.points.push_back(0.1 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized());
  cases.push_back(sphere);
  cases.push_back({"dented sphere 200k vertices", nsq::test::dented_sphere(500, 201).vertices});
  Case cube{"cube grid 21^3 (coplanar faces)", {}};
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k <= 20; ++k)
        cube.points.push_back(Eigen::Vector3d(i, j, k) * 0.005);
  cases.push_back(cube);
  for (double thickness : {1e-4, 1e-7, 1e-10, 0.0}) {
    Case flat{"10 cm square, 1000 points, z within " + std::to_string(thickness) + " m", {}};
    for (int i = 0; i < 1000; ++i)
      flat.points.push_back({unit(rng), unit(rng), thickness * unit(rng) / 0.05});
    cases.push_back(flat);
  }
  Case duplicates{"8 cube corners, each 100 times", {}};
  for (int r = 0; r < 100; ++r)
    for (int c = 0; c < 8; ++c)
      duplicates.points.push_back(Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1) * 0.1);
  cases.push_back(duplicates);
  std::printf("%-44s %-28s %9s   %-28s %9s\n", "input", "convex_hull", "time [s]", "qhull Qt",
              "time [s]");
  for (const Case& c : cases) {
    double t_ours = 0.0, t_qhull = 0.0;
    const std::string a = ours(c.points, t_ours), b = qhull(c.points, t_qhull);
    std::printf("%-44s %-28.28s %9.4f   %-28.28s %9.4f\n", c.name.c_str(), a.c_str(), t_ours,
                b.c_str(), t_qhull);
  }
  return 0;
}
