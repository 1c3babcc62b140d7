// abcd: where a mesh is placed in the world.
#pragma once
#include "abcd/export.hpp"

#include <span>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace abcd {

/// A mesh's placement in the world: an affine map from its own frame (a
/// rigid pose in practice; scale is allowed). Doubles, so that coordinates
/// far from the origin keep their precision up to the narrow phase.
/// Composed as matrices are: translation(t) * rotation(deg, axis) turns,
/// then moves.
using Pose = glm::dmat4;

/// A move by `offset`.
ABCD_API Pose translation(const glm::dvec3& offset);

/// A turn by `degrees` about `axis` (any length but zero) through the
/// origin, counter-clockwise looking down the axis. Throws abcd::InputError
/// for a zero or non-finite axis or a non-finite angle.
ABCD_API Pose rotation(double degrees, const glm::dvec3& axis);

/// The matrix of 16 numbers as a math text prints it, row by row
/// (translation in the last column): what collide's --batch poses and the
/// Python module take. Throws abcd::InputError for a non-finite entry.
ABCD_API Pose pose_from_rows(std::span<const double, 16> rows);

}  // namespace abcd
