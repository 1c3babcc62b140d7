// Bullet 3 as its users would use it for moving, deforming and tearing meshes.
//
// Shape: btGImpactMeshShape, the concave shape Bullet documents for moving
// and deforming triangle meshes (btBvhTriangleMeshShape is for static
// ones). Deformation: new vertices, then postUpdate() and updateBound(),
// which refit its quantized BVH (the quantization of the last build is kept:
// Bullet clamps a box that leaves the build's bounds plus one unit). Topology
// change (or a new vertex count): a new mesh interface and shape, and the
// object's cached pairs cleaned from the broadphase, as Bullet asks after a
// shape change.
//
// Margin 0 (GImpact's default is 0.01): the margin is a contact skin for the
// solver, and with it Bullet reports triangles that are merely near.
//
// All pairs: the world runs as stepSimulation() runs it (AABBs, dbvt
// broadphase, dispatcher). For two GImpact meshes the GImpact algorithm finds
// the triangle pairs whose quantized BVH boxes overlap
// (btGImpactQuantizedBvh::find_collision), tests each with Bullet's own
// triangle test (overlap_test_conservative, then
// find_triangle_collision_clip_method) and adds a contact point per point
// that test returns. The persistent manifold keeps only 4 of them, but every
// one passes through gContactAddedCallback (objects flagged
// CF_CUSTOM_MATERIAL_CALLBACK) with its part and triangle index on each
// side: that callback is where this peer takes the pairs, so it counts
// exactly the pairs Bullet's narrow phase decided collide. That triangle test
// is a penetration test for contact generation, not an intersection test:
// the reference decides what it got.
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <BulletCollision/Gimpact/btGImpactCollisionAlgorithm.h>
#include <BulletCollision/Gimpact/btGImpactShape.h>
#include <btBulletCollisionCommon.h>

#include "collect.hpp"
#include "peer.hpp"

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

// gContactAddedCallback is a global without a user pointer: the frame in
// progress on this thread collects into `sink`.
thread_local PairCollector* sink = nullptr;

bool contact_added(btManifoldPoint&, const btCollisionObjectWrapper* wrap0, int part0, int index0,
                   const btCollisionObjectWrapper* wrap1, int part1, int index1)
{
    // One btIndexedMesh per shape: part 0 on both sides, indices are triangle indices.
    if (sink && part0 == 0 && part1 == 0)
        sink->add(static_cast<std::uint32_t>(wrap0->getCollisionObject()->getUserIndex()),
                  static_cast<std::uint32_t>(index0),
                  static_cast<std::uint32_t>(wrap1->getCollisionObject()->getUserIndex()),
                  static_cast<std::uint32_t>(index1));
    return false;  // the contact point is left as it is
}

// Installs the callback and the sink for one frame and puts back what was there.
class CollectContacts {
public:
    explicit CollectContacts(PairCollector& collector) : previous_callback_(gContactAddedCallback)
    {
        gContactAddedCallback = contact_added;
        sink = &collector;
    }
    ~CollectContacts()
    {
        gContactAddedCallback = previous_callback_;
        sink = nullptr;
    }
    CollectContacts(const CollectContacts&) = delete;
    CollectContacts& operator=(const CollectContacts&) = delete;

private:
    ContactAddedCallback previous_callback_;
};

struct Body {
    // Each member points into the ones above it, so that it is destroyed first.
    std::vector<btScalar> vertices;  // x, y, z per vertex, in the object's frame, scaled
    std::vector<int> indices;
    std::unique_ptr<btTriangleIndexVertexArray> mesh;
    std::unique_ptr<btGImpactMeshShape> shape;
    std::unique_ptr<btCollisionObject> object;
    double scale = 1.0;
};

class BulletPeer final : public Peer {
public:
    BulletPeer() { btGImpactCollisionAlgorithm::registerAlgorithm(&dispatcher_); }

    std::string name() const override
    {
        return "Bullet " + std::to_string(btGetVersion() / 100) + "." + std::to_string(btGetVersion() % 100) +
               " (GImpact, dbvt broadphase)";
    }

    FrameResult frame(std::span<const Object> objects) override
    {
        const auto start = Clock::now();
        const bool first = bodies_.empty();
        const std::vector<RigidPose> poses = split_poses("Bullet", objects, bodies_.size());
        FrameResult out;
        if (first) bodies_.resize(objects.size());
        for (std::size_t i = 0; i < objects.size(); ++i) {
            const Object& object = objects[i];
            Body& body = bodies_[i];
            const RigidPose& rigid = poses[i];
            if (first || object.retopologized || 3 * object.mesh.positions.size() != body.vertices.size()) {
                build(body, object.mesh, rigid.scale, i);
                ++out.builds;
            } else if (object.deformed || scale_changed(rigid.scale, body.scale)) {
                fill_vertices(body, object.mesh, rigid.scale);
                body.shape->postUpdate();
                body.shape->updateBound();
                ++out.refits;
            }
            const btMatrix3x3 basis(btScalar(rigid.rotation[0][0]), btScalar(rigid.rotation[1][0]),
                                    btScalar(rigid.rotation[2][0]), btScalar(rigid.rotation[0][1]),
                                    btScalar(rigid.rotation[1][1]), btScalar(rigid.rotation[2][1]),
                                    btScalar(rigid.rotation[0][2]), btScalar(rigid.rotation[1][2]),
                                    btScalar(rigid.rotation[2][2]));  // row by row
            body.object->setWorldTransform(
                btTransform(basis, btVector3(btScalar(rigid.translation.x), btScalar(rigid.translation.y),
                                             btScalar(rigid.translation.z))));
        }
        world_.updateAabbs();
        out.update_ms = ms_since(start);

        PairCollector collector;
        {
            const CollectContacts collecting(collector);
            const auto broad_start = Clock::now();
            world_.computeOverlappingPairs();
            out.broad_ms = ms_since(broad_start);
            const auto narrow_start = Clock::now();
            dispatcher_.dispatchAllCollisionPairs(broadphase_.getOverlappingPairCache(), world_.getDispatchInfo(),
                                                  &dispatcher_);
            for (std::size_t i = 0; i < objects.size(); ++i)
                if (objects[i].self_collision) collide_self(bodies_[i]);
            out.narrow_ms = ms_since(narrow_start);
        }
        out.collisions = collector.finish(objects);
        out.ms = ms_since(start);
        return out;
    }

private:
    static void fill_vertices(Body& body, abcd::MeshView mesh, double scale)
    {
        body.vertices.resize(3 * mesh.positions.size());
        for (std::size_t v = 0; v < mesh.positions.size(); ++v)
            for (int k = 0; k < 3; ++k) body.vertices[3 * v + k] = btScalar(scale * mesh.positions[v][k]);
    }

    void build(Body& body, abcd::MeshView mesh, double scale, std::size_t index)
    {
        Body fresh;
        fill_vertices(fresh, mesh, scale);
        fresh.indices.reserve(3 * mesh.triangles.size());
        for (const auto& t : mesh.triangles)
            for (int k = 0; k < 3; ++k) fresh.indices.push_back(static_cast<int>(t[k]));
        fresh.mesh = std::make_unique<btTriangleIndexVertexArray>(
            static_cast<int>(mesh.triangles.size()), fresh.indices.data(), int(3 * sizeof(int)),
            static_cast<int>(mesh.positions.size()), fresh.vertices.data(), int(3 * sizeof(btScalar)));
        fresh.shape = std::make_unique<btGImpactMeshShape>(fresh.mesh.get());
        fresh.shape->setMargin(0);
        fresh.shape->updateBound();
        fresh.scale = scale;
        const bool in_world = body.object != nullptr;
        if (in_world) {
            // The pair cache holds algorithms made for the old shape.
            broadphase_.getOverlappingPairCache()->cleanProxyFromPairs(body.object->getBroadphaseHandle(),
                                                                       &dispatcher_);
            fresh.object = std::move(body.object);
        } else {
            fresh.object = std::make_unique<btCollisionObject>();
            fresh.object->setUserIndex(static_cast<int>(index));
            // Kinematic: placed by the scene, not simulated. The custom material
            // flag is what makes Bullet call gContactAddedCallback.
            fresh.object->setCollisionFlags(btCollisionObject::CF_KINEMATIC_OBJECT |
                                            btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
        }
        fresh.object->setCollisionShape(fresh.shape.get());
        // The old shape, then its mesh, then its arrays go with `fresh` at the
        // end of this scope, in reverse declaration order.
        std::swap(body, fresh);
        if (!in_world) world_.addCollisionObject(body.object.get());
    }

    // Bullet's world never pairs an object with itself; the GImpact algorithm
    // is run on the object against itself, as the dispatcher would run it on
    // a pair (btCollisionWorld::contactPairTest does the same, but asks for
    // the closest-point algorithms, which GImpact does not register).
    void collide_self(Body& body)
    {
        const btCollisionObjectWrapper wrap(nullptr, body.shape.get(), body.object.get(),
                                            body.object->getWorldTransform(), -1, -1);
        btCollisionAlgorithm* algorithm = dispatcher_.findAlgorithm(&wrap, &wrap, nullptr, BT_CONTACT_POINT_ALGORITHMS);
        btManifoldResult result(&wrap, &wrap);
        algorithm->processCollision(&wrap, &wrap, world_.getDispatchInfo(), &result);
        algorithm->~btCollisionAlgorithm();
        dispatcher_.freeCollisionAlgorithm(algorithm);
    }

    // Declaration order is destruction order backwards: the world's destructor
    // still reaches the broadphase, the dispatcher and every object.
    btDefaultCollisionConfiguration configuration_;
    btCollisionDispatcher dispatcher_{&configuration_};
    btDbvtBroadphase broadphase_;
    std::vector<Body> bodies_;
    btCollisionWorld world_{&dispatcher_, &broadphase_, &configuration_};
};

}  // namespace

std::unique_ptr<Peer> make_bullet() { return std::make_unique<BulletPeer>(); }

}  // namespace bench
