// abcd: where a mesh is placed in the world.
#pragma once

#include <glm/mat4x4.hpp>

namespace abcd {

/// A mesh's placement in the world: an affine map from its own frame (a
/// rigid pose in practice; scale is allowed). Doubles, so that coordinates
/// far from the origin keep their precision up to the narrow phase.
using Pose = glm::dmat4;

}  // namespace abcd
