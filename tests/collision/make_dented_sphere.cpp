// make_dented_sphere NU NV FILE.stl: writes the dented test sphere (tests/collision/
// dented_sphere.hpp) with 2 NU (NV − 1) triangles, so that large test meshes are made at build
// time instead of being committed.

#include <cstdio>
#include <cstdlib>

#include "dented_sphere.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: make_dented_sphere NU NV FILE.stl\n");
    return 2;
  }
  const int nu = std::atoi(argv[1]), nv = std::atoi(argv[2]);
  if (nu < 3 || nv < 2) {
    std::fprintf(stderr, "make_dented_sphere: NU must be >= 3 and NV >= 2\n");
    return 2;
  }
  nsq::test::write_binary_stl(nsq::test::dented_sphere(nu, nv), argv[3]);
  return 0;
}
