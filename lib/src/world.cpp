// Many objects: world boxes, sort and sweep, then one pipeline run for every
// overlapping pair and self-colliding object, their cells sharing A-buffers.
#include "abcd/world.hpp"

#include <chrono>
#include <map>
#include <string>
#include <utility>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "broadphase.hpp"
#include "context_binding.hpp"
#include "gl_state.hpp"
#include "pipeline.hpp"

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
    detail::ContextBinding context;
    detail::Pipeline pipeline;
    std::map<ObjectId, Object> objects;  // ordered: frames list pairs by id
    ObjectId next = 0;

    explicit Impl(detail::ContextBinding binding) : context(std::move(binding)) {}

    Object& find(ObjectId id)
    {
        const auto it = objects.find(id);
        if (it == objects.end()) throw InputError("world has no object " + std::to_string(id));
        return it->second;
    }
};

World::World(const Context& context)
{
    detail::ContextBinding binding(context, "World");
    const detail::GlStateGuard gl_state;
    impl_ = std::make_unique<Impl>(std::move(binding));
}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World()
{
    // Destroyed after its context, or on another thread: the GL objects are
    // the context's to free (or already gone), not the current one's.
    if (impl_ && !impl_->context.current()) {
        const detail::OrphanedObjects orphaned;
        impl_.reset();
    }
}

ObjectId World::add(Mesh mesh, const Pose& pose, bool self_collision)
{
    validate(mesh, "object " + std::to_string(impl_->next));
    detail::check_pose(pose, "object " + std::to_string(impl_->next));
    const ObjectId id = impl_->next++;
    impl_->objects.emplace(id, Object{std::move(mesh), pose, self_collision});
    return id;
}

void World::remove(ObjectId id)
{
    impl_->find(id);
    impl_->objects.erase(id);
}

void World::set_pose(ObjectId id, const Pose& pose)
{
    Object& object = impl_->find(id);
    detail::check_pose(pose, "object " + std::to_string(id));
    object.pose = pose;
}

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
    impl_->context.require_current("World::collide");
    const detail::GlStateGuard gl_state;
    options.validate();
    // World positions once per object and frame, shared by all its queries.
    std::vector<ObjectId> ids;
    std::vector<std::vector<glm::dvec3>> world;
    std::vector<detail::Aabb> boxes;
    for (const auto& [id, object] : impl_->objects) {
        ids.push_back(id);
        world.push_back(detail::to_world(object.mesh, object.pose, "object " + std::to_string(id)));
        boxes.push_back(detail::bounds(world.back()));
    }
    // Options::max_queries: self-collisions first, then the pairs.
    const auto limit = static_cast<std::size_t>(options.max_queries);
    std::size_t selves = 0;
    for (const auto& entry : impl_->objects) selves += entry.second.self_collision ? 1 : 0;
    std::size_t box_pairs = 0;
    const auto overlapping = detail::overlapping_pairs(boxes, limit - std::min(selves, limit), &box_pairs);
    Frame frame;
    frame.box_pairs = box_pairs;
    std::size_t self_queries = 0;

    // Self-collision of object i sorts before its pairs (i, j > i).
    std::vector<detail::Task> tasks;
    std::vector<std::pair<ObjectId, ObjectId>> owners;
    std::size_t next_pair = 0;
    for (std::uint32_t i = 0; i < ids.size(); ++i) {
        const Object& a = impl_->objects.at(ids[i]);
        if (a.self_collision && self_queries++ < limit) {
            tasks.push_back({a.mesh, world[i], a.mesh, world[i], true});
            owners.emplace_back(ids[i], ids[i]);
        }
        for (; next_pair < overlapping.size() && overlapping[next_pair].first == i; ++next_pair) {
            const std::uint32_t j = overlapping[next_pair].second;
            tasks.push_back({a.mesh, world[i], impl_->objects.at(ids[j]).mesh, world[j], false});
            owners.emplace_back(ids[i], ids[j]);
        }
    }
    frame.broadphase_ms = ms_since(start);

    auto run = impl_->pipeline.run(tasks, options);
    for (std::size_t t = 0; t < tasks.size(); ++t)
        if (!run.results[t].pairs.empty())
            frame.collisions.push_back({owners[t].first, owners[t].second, std::move(run.results[t])});
    frame.stats = run.totals;
    frame.stats.queries_skipped = selves + box_pairs - tasks.size();
    if (frame.stats.queries_skipped > 0)
        log(LogLevel::Warning, std::to_string(frame.stats.queries_skipped) + " of " +
                                   std::to_string(selves + box_pairs) +
                                   " queries not run (Options::max_queries): their pairs are missed");
    frame.stats.broadphase_ms += frame.broadphase_ms;
    frame.total_ms = frame.stats.total_ms = ms_since(start);
    return frame;
}

} // namespace abcd
