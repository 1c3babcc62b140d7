// abcd-bench: the libraries the benchmark runs beside abcd (FCL, Bullet and
// the exact CGAL reference), each used as its own users would use it, behind
// one frame-by-frame interface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "abcd/detector.hpp"

namespace bench {

/// One object of a scene in one frame. The peer reads the mesh during
/// frame() only and copies what it keeps.
struct Object {
    abcd::MeshView mesh;          ///< in the object's own frame
    abcd::Pose pose{1.0};         ///< a rotation and a translation, optionally times a uniform scale
    bool deformed = true;         ///< positions changed since the previous frame (true on the first)
    bool retopologized = true;    ///< triangles changed since the previous frame (true on the first)
    bool self_collision = false;  ///< also report this object's own intersecting triangles
};

/// The colliding triangles of objects a < b (triangle of a first), or of one
/// object with itself (a == b: pairs ia < ib of triangles sharing no vertex
/// index, abcd's convention). Pairs are sorted and distinct.
struct ObjectPairs {
    std::uint32_t a = 0, b = 0;
    std::vector<abcd::TrianglePair> pairs;
    friend bool operator==(const ObjectPairs&, const ObjectPairs&) = default;
};

/// What a peer found in one frame, and what it cost (steady clock, ms).
struct FrameResult {
    std::vector<ObjectPairs> collisions;  ///< object pairs with at least one pair, sorted by (a, b)
    double ms = 0.0;                      ///< the whole frame()
    double update_ms = 0.0;  ///< bringing the peer's structures up to date: poses, refits, builds (0 for the exact
                             ///< peer, which keeps none)
    double broad_ms = 0.0;   ///< object pairs whose bounds overlap
    double narrow_ms = 0.0;  ///< triangle pairs of those object pairs and of self-colliding objects
    std::size_t builds = 0;  ///< objects whose hierarchy was built this frame (first frame, topology change)
    std::size_t refits = 0;  ///< objects whose hierarchy was refitted this frame (deformation)
};

class Peer {
public:
    virtual ~Peer() = default;
    /// The library, its version and how it is used, e.g. "FCL 0.7.0 (OBBRSS, dynamic AABB tree)".
    virtual std::string name() const = 0;
    /// Called once per frame with every object, in the same count and order
    /// each frame (a new scene needs a new peer). FCL and Bullet throw
    /// std::invalid_argument for a changed object count or a pose they cannot
    /// take.
    virtual FrameResult frame(std::span<const Object> objects) = 0;
};

/// FCL 0.7: a BVHModel<OBBRSS> per object kept across frames (refitted on
/// deformation, rebuilt on a topology change), placed by its CollisionObject's
/// transform, a DynamicAABBTreeCollisionManager over all objects, and every
/// contact requested. FCL has no self-collision of one model: the model is
/// collided with itself and pairs sharing a vertex are dropped.
std::unique_ptr<Peer> make_fcl();

/// Bullet 3: a btGImpactMeshShape per object (refitted on deformation, rebuilt
/// on a topology change) in a btCollisionWorld with btDbvtBroadphase and the
/// GImpact algorithm, margin 0, every contact point taken from Bullet's
/// contact-added callback (manifolds keep only 4). Bullet never pairs an object
/// with itself: for self-collision the GImpact algorithm is dispatched on the
/// object against itself and pairs sharing a vertex are dropped.
std::unique_ptr<Peer> make_bullet();

/// The reference: object boxes, then for each overlapping object pair (and
/// each self-colliding object) every intersecting triangle pair decided by
/// CGAL's exact predicates (tests/support/reference.hpp).
std::unique_ptr<Peer> make_exact();

}  // namespace bench
