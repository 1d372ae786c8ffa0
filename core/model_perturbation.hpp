#pragma once
// Models that differ from the one loaded, as a real controller's model differs from the robot:
// a payload the plant carries, and the controller's own mass and inertia errors (issue 14).

#include <cstdint>

#include "core/model.hpp"

namespace nsq::core {

/// The model with `payload` (given in `link`'s frame) rigidly added to the body carrying
/// `link`: masses add, the inertia by the parallel-axis theorem. Precondition: `link` moves.
Model with_payload(const Model& model, int link, const Inertial& payload);

/// The model with each moving body's mass and rotational inertia scaled by its own factor
/// (1 + e), e drawn uniformly from [−relative, relative] by std::mt19937_64(seed) through the
/// project's own bits-to-number mapping (the same on every platform); centres of mass kept.
/// Precondition: 0 ≤ relative < 1.
Model with_mass_error(const Model& model, double relative, std::uint64_t seed);

}  // namespace nsq::core
