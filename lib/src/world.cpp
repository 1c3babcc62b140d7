// Many objects: world boxes, sort and sweep, then the pair pipeline per
// overlapping pair and the self pipeline per self-colliding object.
#include "abcd/world.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>

#include "abcd/error.hpp"
#include "broadphase.hpp"

namespace abcd {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Object {
    Mesh mesh;
    Pose pose{1.0};
    bool self_collision = false;
};

} // namespace

struct World::Impl {
    Detector detector;
    std::map<ObjectId, Object> objects;  // ordered: frames list pairs by id
    ObjectId next = 0;

    explicit Impl(const Context& context) : detector(context) {}

    Object& find(ObjectId id)
    {
        const auto it = objects.find(id);
        if (it == objects.end()) throw Error("world has no object " + std::to_string(id));
        return it->second;
    }
};

World::World(const Context& context) : impl_(std::make_unique<Impl>(context)) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

ObjectId World::add(Mesh mesh, const Pose& pose, bool self_collision)
{
    validate(mesh, "object " + std::to_string(impl_->next));
    const ObjectId id = impl_->next++;
    impl_->objects.emplace(id, Object{std::move(mesh), pose, self_collision});
    return id;
}

void World::remove(ObjectId id)
{
    impl_->find(id);
    impl_->objects.erase(id);
}

void World::set_pose(ObjectId id, const Pose& pose) { impl_->find(id).pose = pose; }

void World::set_positions(ObjectId id, std::span<const glm::vec3> positions)
{
    Object& object = impl_->find(id);
    Mesh changed{{positions.begin(), positions.end()}, object.mesh.triangles};
    validate(changed, "object " + std::to_string(id));
    object.mesh = std::move(changed);
}

void World::set_triangles(ObjectId id, std::span<const glm::uvec3> triangles)
{
    Object& object = impl_->find(id);
    Mesh changed{object.mesh.positions, {triangles.begin(), triangles.end()}};
    validate(changed, "object " + std::to_string(id));
    object.mesh = std::move(changed);
}

void World::set_self_collision(ObjectId id, bool on) { impl_->find(id).self_collision = on; }

MeshView World::mesh(ObjectId id) const { return impl_->find(id).mesh; }

std::size_t World::size() const { return impl_->objects.size(); }

Frame World::collide(const Options& options)
{
    const auto start = Clock::now();
    options.validate();
    std::vector<ObjectId> ids;
    std::vector<detail::Aabb> boxes;
    for (const auto& [id, object] : impl_->objects) {
        detail::Aabb box;
        for (const auto& p : object.mesh.positions) box.extend(glm::dvec3(object.pose * glm::dvec4(glm::dvec3(p), 1.0)));
        ids.push_back(id);
        boxes.push_back(box);
    }
    const auto overlapping = detail::overlapping_pairs(boxes);
    Frame frame;
    frame.box_pairs = overlapping.size();
    frame.broadphase_ms = ms_since(start);

    // Self-collision of object i sorts before its pairs (i, j > i).
    auto add_up = [&frame](const Stats& s) {
        Stats& f = frame.stats;
        f.views += s.views;
        f.passes += s.passes;
        f.samples = std::max(f.samples, s.samples);
        f.triangles_rendered += s.triangles_rendered;
        f.fragments += s.fragments;
        f.fragments_captured += s.fragments_captured;
        f.max_depth_complexity = std::max(f.max_depth_complexity, s.max_depth_complexity);
        f.overflowed_pixels += s.overflowed_pixels;
        f.pcs += s.pcs;
        f.pcs_unique += s.pcs_unique;
        f.collisions += s.collisions;
        f.feedback_regrows += s.feedback_regrows;
        f.broadphase_ms += s.broadphase_ms;
        f.gpu_surface_ms += s.gpu_surface_ms;
        f.gpu_pcs_ms += s.gpu_pcs_ms;
        f.gpu_wall_ms += s.gpu_wall_ms;
        f.narrowphase_ms += s.narrowphase_ms;
    };
    std::size_t next_pair = 0;
    for (std::uint32_t i = 0; i < ids.size(); ++i) {
        const Object& a = impl_->objects.at(ids[i]);
        if (a.self_collision) {
            Result r = impl_->detector.collide_self(a.mesh, a.pose, options);
            add_up(r.stats);
            if (!r.pairs.empty()) frame.collisions.push_back({ids[i], ids[i], std::move(r)});
        }
        for (; next_pair < overlapping.size() && overlapping[next_pair].first == i; ++next_pair) {
            const std::uint32_t j = overlapping[next_pair].second;
            const Object& b = impl_->objects.at(ids[j]);
            Result r = impl_->detector.collide(a.mesh, a.pose, b.mesh, b.pose, options);
            add_up(r.stats);
            if (!r.pairs.empty()) frame.collisions.push_back({ids[i], ids[j], std::move(r)});
        }
    }
    frame.total_ms = ms_since(start);
    frame.stats.broadphase_ms += frame.broadphase_ms;
    frame.stats.total_ms = frame.total_ms;
    return frame;
}

} // namespace abcd
