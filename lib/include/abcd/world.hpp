// abcd: many objects, posed, deforming and fracturing, collided once a frame.
#pragma once
#include "abcd/export.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "abcd/debug_draw.hpp"
#include "abcd/detector.hpp"
#include "abcd/picture.hpp"
#include "abcd/volume.hpp"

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
struct ABCD_API Frame {
    std::vector<ObjectResult> collisions;
    std::size_t box_pairs = 0;       ///< object pairs whose boxes overlap and whose filters let them meet (all queried
                                     ///< unless Stats::queries_skipped)
    std::size_t filtered_pairs = 0;  ///< object pairs whose boxes overlap but a filter kept apart
    /// A contact callback asked to stop: the queries after that one were not
    /// run, and `collisions` holds what was found until then.
    bool stopped = false;
    /// The whole frame's work: sizes and times added up over every query
    /// (colliding or not), each shared A-buffer once; broadphase_ms
    /// includes the World's sweep over the boxes, total_ms is the whole call.
    Stats stats;

    /// The result of objects a and b (in either order; a == b for a
    /// self-collision), or nullptr where they do not collide this frame.
    /// A binary search: collisions are sorted.
    const ObjectResult* find(ObjectId a, ObjectId b) const;
};

/// The intersection volume of two colliding objects (a < b).
struct ObjectVolume {
    ObjectId a = 0, b = 0;
    VolumeResult result;
};

/// Which objects may meet, as in Bullet's and FCL's broad phases: objects i
/// and j are queried only where (group_i & mask_j) != 0 and
/// (group_j & mask_i) != 0. By default everything meets everything.
struct CollisionFilter {
    std::uint32_t group = 1;
    std::uint32_t mask = ~std::uint32_t(0);
};

/// A further say per object pair (a < b) whose boxes overlap and whose
/// filters meet: false skips it (bodies joined by a hinge, a hand and what it
/// holds). Called during World::collide on its thread, in no given order.
/// It may read the world (user_data, filter, mesh) but not change it: a
/// change (add, remove, set_*) or a nested collide() throws abcd::Error.
using PairFilter = std::function<bool(ObjectId a, ObjectId b)>;

/// Receives one colliding object pair's result during World::collide (see
/// there); false stops the frame.
using ContactCallback = std::function<bool(ObjectId a, ObjectId b, const Result& result)>;

/// Objects for simulation code. Meshes are moved or copied in (add), or
/// read in place from caller memory (add_view); nothing is precomputed, so a new pose, new vertex positions
/// (deformation) or new triangles (fracture) take effect at the next collide() with no rebuild. Every object pair whose
/// world boxes overlap, and every self-colliding object, is queried with the same options; their cells share A-buffers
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
    /// set_pose, set_positions, set_triangles and set_mesh do, leaving it
    /// unchanged).
    ObjectId add(Mesh mesh, const Pose& pose = Pose(1.0), bool self_collision = false);
    /// Adds an object whose mesh stays in caller memory, in any layout
    /// MeshArrays describes: nothing is copied in. The arrays are read at
    /// every collide() (so deformation in place needs no call, and is
    /// validated there), until remove() or set_view(); the caller keeps them
    /// alive and as large as the view says until then.
    ObjectId add_view(const MeshArrays& mesh, const Pose& pose = Pose(1.0), bool self_collision = false);
    /// A temporary mesh would be gone before the first collide(): add() it
    /// (moved in), or keep it alive and pass it by name.
    ObjectId add_view(Mesh&& mesh, const Pose& pose = Pose(1.0), bool self_collision = false) = delete;
    /// Points an object at other caller arrays (a reallocated buffer, a
    /// fracture), or an owned object at caller memory.
    void set_view(ObjectId id, const MeshArrays& mesh);
    void set_view(ObjectId id, Mesh&& mesh) = delete;  ///< as add_view: set_mesh() moves one in
    /// Removes it; its id is not reused. Throws abcd::Error for an unknown id.
    void remove(ObjectId id);
    void set_pose(ObjectId id, const Pose& pose);
    /// Deformation: new positions (any count, as long as the triangles index
    /// them), copied in; a view object becomes an owned one.
    void set_positions(ObjectId id, std::span<const glm::vec3> positions);
    /// Topology change (fracture, tearing): new triangles over the current positions.
    void set_triangles(ObjectId id, std::span<const glm::uvec3> triangles);
    /// New positions and triangles at once, for a change where neither fits
    /// the other's old version (a tear that adds vertices and retriangulates):
    /// validated together, moved in; a view object becomes an owned one.
    void set_mesh(ObjectId id, Mesh mesh);
    void set_self_collision(ObjectId id, bool on);
    void set_filter(ObjectId id, const CollisionFilter& filter);
    CollisionFilter filter(ObjectId id) const;
    /// One filter for the whole world; an empty function removes it.
    void set_pair_filter(PairFilter filter);
    /// The caller's own pointer for the object (its body, its entity): kept
    /// and handed back as it is, never dereferenced. nullptr by default.
    void set_user_data(ObjectId id, void* data);
    void* user_data(ObjectId id) const;

    /// The mesh as the world reads it: its own arrays (valid until the
    /// object changes) or the caller's (add_view).
    MeshArrays mesh(ObjectId id) const;
    /// The object's pose as last set.
    Pose pose(ObjectId id) const;
    std::size_t size() const;

    /// One frame: the broad phase over all objects, then a query per
    /// overlapping pair and per self-colliding object, in shared A-buffers.
    Frame collide(const Options& options = {});
    /// The part of a frame that involves object `id`: its queries against
    /// every other object whose box overlaps its own and whose filters meet
    /// it, and its self-collision if it is marked. The same pairs as those
    /// collide() lists for `id`; every object is still posed (their boxes
    /// decide), but only these queries are rendered. Throws abcd::Error for
    /// an unknown id.
    Frame collide_object(ObjectId id, const Options& options = {});
    /// collide(), calling `on_contact` with each colliding object pair (a <=
    /// b; a == b for a self-collision) and its result as soon as that pair's
    /// narrow phase is done, in the frame's order, a batch of queries at a
    /// time (Options::max_memory_mib sets the batches). Returning false stops
    /// the frame there: nothing more is rendered, and the Frame says
    /// `stopped`. The result is only valid during the call; the callback may
    /// read the world but not change it (as a pair filter).
    Frame collide(const Options& options, const ContactCallback& on_contact);
    Frame collide_object(ObjectId id, const Options& options, const ContactCallback& on_contact);
    /// The queries between two sets of objects: every pair of objects, one
    /// from each set, whose boxes overlap and whose filters meet (each pair
    /// once, also where both objects are in both sets), and the
    /// self-collision of a marked object that is in both sets. The same pairs
    /// as those collide() lists for them; a set may repeat an id, and an
    /// empty set meets nothing. collide_sets({id}, every id) is
    /// collide_object(id). Throws abcd::Error for an unknown id.
    Frame collide_sets(std::span<const ObjectId> first, std::span<const ObjectId> second, const Options& options = {});
    Frame collide_sets(std::span<const ObjectId> first, std::span<const ObjectId> second, const Options& options,
                       const ContactCallback& on_contact);

    /// The intersection volume (Detector::intersection_volume) of every
    /// colliding pair of distinct objects in `frame`, in the frame's order,
    /// of the objects as they are posed now (normally: right after the
    /// collide() that made `frame`); self-collisions have none. Each object
    /// must be closed: abcd::InputError naming it otherwise (the check runs
    /// once per triangle array). Volume's GL objects are built on the first
    /// call.
    std::vector<ObjectVolume> intersection_volumes(const Frame& frame, const VolumeOptions& options = {});

    /// A picture of every object as posed now, `frame`'s colliding triangles
    /// highlighted and its segments drawn, objects in id order taking A's
    /// and B's colours in turn; as abcd::draw (options, errors), on the
    /// World's context. Throws abcd::InputError where the frame names an
    /// object the world no longer has or a triangle its mesh lacks.
    Image draw(const Frame& frame, const PictureOptions& options = {}) const;
    /// abcd::debug_draw of each of `frame`'s collisions, in the frame's
    /// order, with each object's mesh and pose as they are now. Throws as
    /// draw() does.
    void debug_draw(const Frame& frame, DebugDraw& out, const DebugDrawOptions& options = {}) const;

private:
    struct Impl;
    // The objects a query of part of the world involves (collide_object: all
    // objects as the second set).
    struct Sets {
        std::span<const ObjectId> first, second;
        bool second_is_everything = false;
    };
    Frame run_frame(const Options& options, const Sets* sets, const ContactCallback& on_contact);
    std::unique_ptr<Impl> impl_;
};

}  // namespace abcd
