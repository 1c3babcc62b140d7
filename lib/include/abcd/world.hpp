// abcd: many objects, posed, deforming and fracturing, collided once a frame.
#pragma once
#include "abcd/export.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "abcd/detector.hpp"

namespace abcd {

using ObjectId = std::uint32_t;

/// The colliding triangles of two objects (a < b), or of one object with
/// itself (a == b, pairs ia < ib of triangles that share no vertex).
struct ObjectResult {
    ObjectId a = 0, b = 0;
    Result result;
};

/// What one frame found: one entry per colliding object pair and per
/// self-colliding object, sorted by (a, b).
struct Frame {
    std::vector<ObjectResult> collisions;
    std::size_t box_pairs = 0;     ///< object pairs whose boxes overlap (all queried unless Stats::queries_skipped)
    double broadphase_ms = 0.0;    ///< world boxes and sort and sweep over them
    double total_ms = 0.0;
    /// The whole frame's work: sizes and times added up over every query
    /// (colliding or not); total_ms includes the world broad phase.
    Stats stats;
};

/// Objects for simulation code. Meshes are copied in; nothing is
/// precomputed, so a new pose, new vertex positions (deformation) or new
/// triangles (fracture) take effect at the next collide() with no rebuild.
/// Every object pair whose world boxes overlap, and every self-colliding
/// object, is queried with the same options; their cells share A-buffers
/// (Options::abuffer_side), so a frame costs a few renders, not one per
/// pair. Thread safety as for Detector: collide() throws abcd::Error where
/// the World's Context is not current or was destroyed; one thread at a time.
class ABCD_API World {
public:
    explicit World(const Context& context);
    World(World&&) noexcept;
    World& operator=(World&&) noexcept;
    ~World();

    /// Adds an object; throws abcd::Error for an invalid mesh or pose (as
    /// set_pose, set_positions and set_triangles do, leaving it unchanged).
    ObjectId add(Mesh mesh, const Pose& pose = Pose(1.0), bool self_collision = false);
    /// Removes it; its id is not reused. Throws abcd::Error for an unknown id.
    void remove(ObjectId id);
    void set_pose(ObjectId id, const Pose& pose);
    /// Deformation: new positions (any count, as long as the triangles index them).
    void set_positions(ObjectId id, std::span<const glm::vec3> positions);
    /// Topology change (fracture, tearing): new triangles over the current positions.
    void set_triangles(ObjectId id, std::span<const glm::uvec3> triangles);
    void set_self_collision(ObjectId id, bool on);

    /// The mesh as the world holds it (valid until the object changes).
    MeshView mesh(ObjectId id) const;
    std::size_t size() const;

    /// One frame: the broad phase over all objects, then a query per
    /// overlapping pair and per self-colliding object, in shared A-buffers.
    Frame collide(const Options& options = {});

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace abcd
