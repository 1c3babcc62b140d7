// FCL 0.7 as its users would use it for moving, deforming and tearing meshes.
//
// Bounding volume: OBBRSS. FCL dispatches mesh-mesh collision of the oriented
// volumes (OBB, RSS, OBBRSS, kIOS) to traversal nodes that take the relative
// transform as it is; for AABB it copies both models and transforms their
// vertices into the world frame on every query, which no user of moving
// meshes wants. OBBRSS collides through its OBB (the tightest overlap test
// FCL has) and is FCL's usual choice for meshes (its own tests, MoveIt).
//
// Deformation: beginUpdateModel / updateSubModel / endUpdateModel(refit,
// bottom-up), FCL's refit. It fits each leaf to the triangle's previous and
// current positions (FCL keeps the previous frame for continuous collision)
// and merges children with OBB::operator+. In 0.7 that merge
// (merge_smalldist) scans corners with if / else-if, so the first corner
// never lowers the minimum: a refitted OBB can leave a vertex of its subtree
// outside (built ones do not), and FCL then misses pairs a fresh build finds.
// Measured when this was written on data/scenes/b_deforming.json: vertices
// up to 0.05 outside their OBB from the first refit on, and 59 of 194128
// colliding pairs lost over its 90 frames. That is what FCL's users get from
// a refit, so it is what this peer counts.
// Topology change (or a new vertex count): a new model (beginModel /
// addSubModel / endModel) in a new CollisionObject, swapped in the manager.
//
// Contacts: CollisionRequest with enable_contact and no contact limit, so
// the traversal never stops early and every intersecting triangle pair FCL's
// triangle test finds is reported (up to two contact points each, merged).
// FCL's triangle test is floating point: the reference decides what it got.
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/config.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "collect.hpp"
#include "peer.hpp"

namespace bench {
namespace {

using Model = fcl::BVHModel<fcl::OBBRSSd>;
using Clock = std::chrono::steady_clock;

void check(int status, const char* call, std::size_t object)
{
    if (status != fcl::BVH_OK)
        throw std::runtime_error("FCL " + std::string(call) + " failed for object " + std::to_string(object) +
                                 " (BVHReturnCode " + std::to_string(status) + ")");
}

struct Body {
    std::shared_ptr<Model> model;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::size_t vertex_count = 0;
    double scale = 1.0;
};

// What the broad phase's callback needs; FCL passes it as void*.
struct Query {
    const fcl::CollisionRequestd& request;
    PairCollector& collector;
    double narrow_ms = 0.0;
};

std::uint32_t index_of(const fcl::CollisionObjectd* object)
{
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(object->getUserData()));
}

// Collides two objects (or one with itself) and collects the triangle pairs
// of every contact: b1 is o1's triangle, b2 is o2's.
void collide(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, Query& query)
{
    const auto start = Clock::now();
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, query.request, result);
    const std::uint32_t a = index_of(o1), b = index_of(o2);
    for (std::size_t k = 0; k < result.numContacts(); ++k) {
        const auto& contact = result.getContact(k);
        query.collector.add(a, static_cast<std::uint32_t>(contact.b1), b, static_cast<std::uint32_t>(contact.b2));
    }
    query.narrow_ms += ms_since(start);
}

bool broad_phase_pair(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data)
{
    collide(o1, o2, *static_cast<Query*>(data));
    return false;  // never done: every overlapping object pair is wanted
}

class FclPeer final : public Peer {
public:
    std::string name() const override { return "FCL " FCL_VERSION " (OBBRSS, dynamic AABB tree)"; }

    FrameResult frame(std::span<const Object> objects) override
    {
        const auto start = Clock::now();
        const bool first = bodies_.empty();
        const std::vector<RigidPose> poses = split_poses("FCL", objects, bodies_.size());
        FrameResult out;
        if (first) bodies_.resize(objects.size());
        for (std::size_t i = 0; i < objects.size(); ++i) {
            const Object& object = objects[i];
            Body& body = bodies_[i];
            const RigidPose& rigid = poses[i];
            if (first || object.retopologized || object.mesh.positions.size() != body.vertex_count) {
                // A new model and object: FCL refuses beginModel() on a built model.
                if (!first) manager_.unregisterObject(body.object.get());
                build(body, object.mesh, rigid.scale, i);
                if (!first) manager_.registerObject(body.object.get());  // its box is set by update() below
                ++out.builds;
            } else if (object.deformed || scale_changed(rigid.scale, body.scale)) {
                refit(body, object.mesh, rigid.scale, i);
                ++out.refits;
            }
            fcl::Matrix3d rotation;
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) rotation(r, c) = rigid.rotation[c][r];
            body.object->setTransform(rotation,
                                      fcl::Vector3d(rigid.translation.x, rigid.translation.y, rigid.translation.z));
            body.object->computeAABB();
        }
        if (first) {
            for (const Body& body : bodies_) manager_.registerObject(body.object.get());
            manager_.setup();
        } else {
            manager_.update();
        }
        out.update_ms = ms_since(start);

        const fcl::CollisionRequestd request(std::numeric_limits<std::size_t>::max(), true);
        PairCollector collector;
        Query query{request, collector};
        const auto broad_start = Clock::now();
        manager_.collide(&query, broad_phase_pair);
        // The manager calls the narrow phase from inside its traversal.
        out.broad_ms = ms_since(broad_start) - query.narrow_ms;
        for (std::size_t i = 0; i < objects.size(); ++i)
            if (objects[i].self_collision) collide(bodies_[i].object.get(), bodies_[i].object.get(), query);
        out.collisions = collector.finish(objects);
        out.narrow_ms = query.narrow_ms;
        out.ms = ms_since(start);
        return out;
    }

private:
    void build(Body& body, abcd::MeshView mesh, double scale, std::size_t index)
    {
        body.model = std::make_shared<Model>();
        std::vector<fcl::Triangle> triangles;
        triangles.reserve(mesh.triangles.size());
        for (const auto& t : mesh.triangles) triangles.emplace_back(t.x, t.y, t.z);
        check(body.model->beginModel(static_cast<int>(mesh.triangles.size()), static_cast<int>(mesh.positions.size())),
              "beginModel", index);
        check(body.model->addSubModel(scaled(mesh, scale), triangles), "addSubModel", index);
        check(body.model->endModel(), "endModel", index);
        body.object = std::make_unique<fcl::CollisionObjectd>(body.model);  // computes the model's local box
        body.object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(index)));
        body.vertex_count = mesh.positions.size();
        body.scale = scale;
    }

    void refit(Body& body, abcd::MeshView mesh, double scale, std::size_t index)
    {
        check(body.model->beginUpdateModel(), "beginUpdateModel", index);
        check(body.model->updateSubModel(scaled(mesh, scale)), "updateSubModel", index);
        check(body.model->endUpdateModel(true, true), "endUpdateModel", index);
        body.model->computeLocalAABB();
        body.scale = scale;
    }

    static std::vector<fcl::Vector3d> scaled(abcd::MeshView mesh, double scale)
    {
        std::vector<fcl::Vector3d> points;
        points.reserve(mesh.positions.size());
        for (const auto& p : mesh.positions) points.emplace_back(scale * p.x, scale * p.y, scale * p.z);
        return points;
    }

    std::vector<Body> bodies_;
    fcl::DynamicAABBTreeCollisionManagerd manager_;
};

}  // namespace

std::unique_ptr<Peer> make_fcl() { return std::make_unique<FclPeer>(); }

}  // namespace bench
