#include "core/model_perturbation.hpp"

#include <cassert>
#include <random>

namespace nsq::core {

Model with_payload(const Model& model, int link, const Inertial& payload) {
  Model out = model;
  const Link& l = out.links.at(link);
  assert(l.joint >= 0);
  Joint& joint = out.joints[l.joint];
  joint.body = combine(joint.body, transform(payload, l.placement));
  out.links[link].inertial = combine(l.inertial, payload);
  return out;
}

Model with_mass_error(const Model& model, double relative, std::uint64_t seed) {
  assert(relative >= 0 && relative < 1);
  Model out = model;
  std::mt19937_64 bits(seed);
  for (Joint& joint : out.joints) {
    // 53 random bits to [0, 1), then to [−relative, relative].
    const double u = static_cast<double>(bits() >> 11) * 0x1.0p-53;
    const double factor = 1.0 + relative * (2.0 * u - 1.0);
    joint.body.mass *= factor;
    joint.body.inertia *= factor;
  }
  return out;
}

}  // namespace nsq::core
