// abcd-bench: what the FCL and Bullet peers share: placing objects by a rigid
// transform, and turning what a library reports into the peers' results.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <span>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>

#include "peer.hpp"

namespace bench {

/// A pose as translation * rotation * uniform scale.
struct RigidPose {
    glm::dmat3 rotation{1.0};
    glm::dvec3 translation{0.0};
    double scale = 1.0;
};

/// Splits `pose` for libraries that place objects by rotation and translation
/// only (FCL's Isometry, Bullet's btTransform): the scale goes into the
/// vertices instead. Throws std::invalid_argument naming `object` for any
/// other pose (shear, non-uniform or negative scale, projection).
RigidPose split_pose(const abcd::Pose& pose, std::size_t object);

/// The checks a frame of a stateful peer starts with: the object count is
/// the previous frame's (unless `previous` is 0, the first frame), and every
/// pose splits; all before anything changes, so that a frame that throws
/// (std::invalid_argument, naming `peer`) leaves the peer as it was.
std::vector<RigidPose> split_poses(const char* peer, std::span<const Object> objects, std::size_t previous);

/// Whether the scale of a pose differs from the one baked into a peer's
/// vertices. cbrt(det) of a turning pose moves in its last bits from frame to
/// frame; below 1e-9 that is rounding (the positions are floats, good to
/// 6e-8), and refitting for it would turn every rigid motion into a deformation.
inline bool scale_changed(double scale, double baked) { return std::abs(scale - baked) > 1e-9 * baked; }

/// Collects the triangle pairs a library reports, in either object order and
/// with repeats (a pair can give several contact points), into ObjectPairs.
class PairCollector {
public:
    /// Triangle `ta` of object `a` touches triangle `tb` of object `b`.
    void add(std::uint32_t a, std::uint32_t ta, std::uint32_t b, std::uint32_t tb);

    /// Sorted, distinct pairs per object pair, a < b with a's triangle first;
    /// for a == b, pairs ia < ib without the triangle itself and its
    /// neighbours (triangles sharing a vertex index of `objects[a]`).
    std::vector<ObjectPairs> finish(std::span<const Object> objects) const;

private:
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<abcd::TrianglePair>> pairs_;
};

/// Milliseconds since `start`.
inline double ms_since(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace bench
