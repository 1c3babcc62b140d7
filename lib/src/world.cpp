// Many objects: world boxes, sort and sweep, then one pipeline run for every
// overlapping pair and self-colliding object, their cells sharing A-buffers.
#include "abcd/world.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <utility>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/context_binding.hpp"
#include "gl/gl_state.hpp"
#include "picture/picture_render.hpp"
#include "pipeline/broadphase.hpp"
#include "pipeline/pipeline.hpp"
#include "volume/volume.hpp"

namespace abcd {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

struct Object {
    Mesh mesh;        // owned (add, set_positions, set_triangles)
    MeshArrays view;  // what is read: `mesh`'s arrays, or the caller's (add_view)
    bool borrowed = false;
    Pose pose{1.0};
    bool self_collision = false;
    CollisionFilter filter;
    void* user_data = nullptr;

    void own(Mesh m)
    {
        mesh = std::move(m);
        view = MeshArrays(mesh.view());
        borrowed = false;
    }
};

}  // namespace

struct World::Impl {
    detail::ContextBinding context;
    detail::Pipeline pipeline;
    std::unique_ptr<detail::VolumePass> volume;  // built on the first intersection_volumes()
    detail::ClosedMeshes closed;
    std::map<ObjectId, Object> objects;  // ordered: frames list pairs by id
    ObjectId next = 0;
    PairFilter pair_filter;
    bool colliding = false;  ///< inside collide(), where a pair filter runs

    explicit Impl(detail::ContextBinding binding) : context(std::move(binding)) {}

    // collide() reads every object while its pair filter runs: a filter that
    // changed the world would pull meshes from under the frame.
    void require_idle(const char* what) const
    {
        if (colliding)
            throw Error(std::string(what) +
                        " during World::collide (from a pair filter?): the world cannot change while it collides");
    }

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
    const detail::CallerStateGuard caller_state(binding);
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
    impl_->require_idle("World::add");
    validate(mesh, "object " + std::to_string(impl_->next));
    detail::check_pose(pose, "object " + std::to_string(impl_->next));
    const ObjectId id = impl_->next++;
    Object& object = impl_->objects[id];
    object.own(std::move(mesh));
    object.pose = pose;
    object.self_collision = self_collision;
    return id;
}

ObjectId World::add_view(const MeshArrays& mesh, const Pose& pose, bool self_collision)
{
    impl_->require_idle("World::add_view");
    validate(mesh, "object " + std::to_string(impl_->next));
    detail::check_pose(pose, "object " + std::to_string(impl_->next));
    const ObjectId id = impl_->next++;
    Object& object = impl_->objects[id];
    object.view = mesh;
    object.borrowed = true;
    object.pose = pose;
    object.self_collision = self_collision;
    return id;
}

void World::set_view(ObjectId id, const MeshArrays& mesh)
{
    impl_->require_idle("World::set_view");
    Object& object = impl_->find(id);
    validate(mesh, "object " + std::to_string(id));
    object.mesh = {};
    object.view = mesh;
    object.borrowed = true;
}

void World::remove(ObjectId id)
{
    impl_->require_idle("World::remove");
    impl_->find(id);
    impl_->objects.erase(id);
}

void World::set_pose(ObjectId id, const Pose& pose)
{
    impl_->require_idle("World::set_pose");
    Object& object = impl_->find(id);
    detail::check_pose(pose, "object " + std::to_string(id));
    object.pose = pose;
}

// The other array as the object reads it now, for set_positions and
// set_triangles on an object that may be a view.
namespace {
std::vector<glm::vec3> positions_of(const Object& object)
{
    if (!object.borrowed) return object.mesh.positions;
    std::vector<glm::vec3> out(object.view.positions.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = glm::vec3(object.view.positions[i]);
    return out;
}
std::vector<glm::uvec3> triangles_of(const Object& object)
{
    if (!object.borrowed) return object.mesh.triangles;
    std::vector<glm::uvec3> out(object.view.triangles.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = object.view.triangles[i];
    return out;
}
}  // namespace

void World::set_positions(ObjectId id, std::span<const glm::vec3> positions)
{
    impl_->require_idle("World::set_positions");
    Object& object = impl_->find(id);
    Mesh changed{{positions.begin(), positions.end()}, triangles_of(object)};
    validate(changed, "object " + std::to_string(id));
    object.own(std::move(changed));
}

void World::set_triangles(ObjectId id, std::span<const glm::uvec3> triangles)
{
    impl_->require_idle("World::set_triangles");
    Object& object = impl_->find(id);
    Mesh changed{positions_of(object), {triangles.begin(), triangles.end()}};
    validate(changed, "object " + std::to_string(id));
    object.own(std::move(changed));
}

void World::set_mesh(ObjectId id, Mesh mesh)
{
    impl_->require_idle("World::set_mesh");
    Object& object = impl_->find(id);
    validate(mesh, "object " + std::to_string(id));
    object.own(std::move(mesh));
}

void World::set_self_collision(ObjectId id, bool on)
{
    impl_->require_idle("World::set_self_collision");
    impl_->find(id).self_collision = on;
}

void World::set_filter(ObjectId id, const CollisionFilter& filter)
{
    impl_->require_idle("World::set_filter");
    impl_->find(id).filter = filter;
}
CollisionFilter World::filter(ObjectId id) const { return impl_->find(id).filter; }
void World::set_pair_filter(PairFilter filter)
{
    // Not even the filter itself: it is running.
    impl_->require_idle("World::set_pair_filter");
    impl_->pair_filter = std::move(filter);
}
void World::set_user_data(ObjectId id, void* data) { impl_->find(id).user_data = data; }
void* World::user_data(ObjectId id) const { return impl_->find(id).user_data; }

MeshArrays World::mesh(ObjectId id) const { return impl_->find(id).view; }

const ObjectResult* Frame::find(ObjectId a, ObjectId b) const
{
    if (a > b) std::swap(a, b);
    const auto it = std::lower_bound(
        collisions.begin(), collisions.end(), std::pair(a, b),
        [](const ObjectResult& r, const std::pair<ObjectId, ObjectId>& key) { return std::pair(r.a, r.b) < key; });
    return it != collisions.end() && it->a == a && it->b == b ? &*it : nullptr;
}

std::size_t World::size() const { return impl_->objects.size(); }

namespace {

// Every object posed for one frame: world positions once per object and
// frame, shared by all its queries; triangles packed once too (a copy only
// for a view of another layout). A view may have changed in place since
// the last frame: it is validated again.
struct PosedObjects {
    std::vector<ObjectId> ids;
    std::vector<const Object*> objects;
    std::vector<detail::PosedMesh> meshes;
    std::vector<detail::Aabb> boxes;
    std::uint64_t bytes_copied = 0;

    explicit PosedObjects(const std::map<ObjectId, Object>& all)
    {
        for (const auto& [id, object] : all) {
            const std::string name = "object " + std::to_string(id);
            if (object.borrowed) validate(object.view, name);
            ids.push_back(id);
            objects.push_back(&object);
            meshes.emplace_back(object.view, object.pose, name);
            boxes.push_back(meshes.back().box);
            bytes_copied += meshes.back().bytes_copied();
        }
    }
};

// A frame's queries and the objects each belongs to.
struct FrameQueries {
    std::vector<detail::Query> queries;
    std::vector<std::pair<ObjectId, ObjectId>> owners;
    std::size_t selves = 0;  // objects marked for self-collision
    std::size_t box_pairs = 0, filtered = 0;
};

// Whether objects i < j of `posed` may meet: their groups and masks, then
// the pair filter.
bool meet(const PosedObjects& posed, std::uint32_t i, std::uint32_t j, const PairFilter& pair_filter)
{
    const CollisionFilter &f = posed.objects[i]->filter, &g = posed.objects[j]->filter;
    if ((f.group & g.mask) == 0 || (g.group & f.mask) == 0) return false;
    return !pair_filter || pair_filter(posed.ids[i], posed.ids[j]);
}

// Options::max_queries: self-collisions first, then the pairs the sweep
// meets; the filters come before the bound, so that it counts real queries.
// Self-collision of object i sorts before its pairs (i, j > i).
FrameQueries plan_queries(const PosedObjects& posed, std::size_t limit, const PairFilter& pair_filter)
{
    FrameQueries plan;
    for (const Object* object : posed.objects) plan.selves += object->self_collision ? 1 : 0;
    const auto meets = [&](std::uint32_t i, std::uint32_t j) { return meet(posed, i, j, pair_filter); };
    const auto overlapping = detail::overlapping_pairs(posed.boxes, limit - std::min(plan.selves, limit),
                                                       &plan.box_pairs, meets, &plan.filtered);
    std::size_t self_queries = 0, next_pair = 0;
    for (std::uint32_t i = 0; i < posed.ids.size(); ++i) {
        if (posed.objects[i]->self_collision && self_queries++ < limit) {
            plan.queries.push_back(detail::Query::self_of(posed.meshes[i]));
            plan.owners.emplace_back(posed.ids[i], posed.ids[i]);
        }
        for (; next_pair < overlapping.size() && overlapping[next_pair].first == i; ++next_pair) {
            const std::uint32_t j = overlapping[next_pair].second;
            plan.queries.push_back(detail::Query::between(posed.meshes[i], posed.meshes[j]));
            plan.owners.emplace_back(posed.ids[i], posed.ids[j]);
        }
    }
    return plan;
}

// The queries between two sets of objects (flags over `posed`), as
// plan_queries would plan them: each pair {i, j} with one in each set once,
// and the self-collision of a marked object in both, sorted as plan_queries
// sorts them (self-collision of i, then its pairs (i, j > i)).
FrameQueries plan_set_queries(const PosedObjects& posed, const std::vector<bool>& first,
                              const std::vector<bool>& second, std::size_t limit, const PairFilter& pair_filter)
{
    std::vector<std::pair<std::uint32_t, std::uint32_t>> wanted;
    const auto n = static_cast<std::uint32_t>(posed.ids.size());
    for (std::uint32_t k = 0; k < n; ++k) {
        if (!first[k]) continue;
        for (std::uint32_t j = 0; j < n; ++j)
            if (second[j] && (j == k ? posed.objects[k]->self_collision
                                     : detail::overlap(posed.boxes[k], posed.boxes[j]).has_value()))
                wanted.emplace_back(std::min(j, k), std::max(j, k));
    }
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    FrameQueries plan;
    for (const auto& [i, l] : wanted) plan.selves += i == l ? 1 : 0;
    // Self-collisions come first under the bound, as in plan_queries.
    std::size_t self_queries = 0, pair_limit = limit - std::min(plan.selves, limit), pair_queries = 0;
    for (const auto& [i, l] : wanted) {
        if (i == l) {
            if (self_queries++ >= limit) continue;
            plan.queries.push_back(detail::Query::self_of(posed.meshes[i]));
        } else {
            if (!meet(posed, i, l, pair_filter)) {
                ++plan.filtered;
                continue;
            }
            ++plan.box_pairs;
            if (pair_queries++ >= pair_limit) continue;
            plan.queries.push_back(detail::Query::between(posed.meshes[i], posed.meshes[l]));
        }
        plan.owners.emplace_back(posed.ids[i], posed.ids[l]);
    }
    return plan;
}

}  // namespace

Pose World::pose(ObjectId id) const { return impl_->find(id).pose; }

Image World::draw(const Frame& frame, const PictureOptions& options) const
{
    impl_->context.require_current("World::draw");
    std::vector<PictureObject> objects;
    std::map<ObjectId, std::size_t> index;
    for (const auto& [id, object] : impl_->objects) {
        const bool even = objects.size() % 2 == 0;  // neighbours in id order tell apart
        index[id] = objects.size();
        objects.push_back({object.view,
                           object.pose,
                           std::vector<bool>(object.view.triangles.size()),
                           even ? palette::kBaseA : palette::kBaseB,
                           even ? palette::kHighlightA : palette::kHighlightB,
                           {}});
    }
    std::vector<Segment> segments;
    for (const ObjectResult& c : frame.collisions) {
        const auto a = index.find(c.a), b = index.find(c.b);
        if (a == index.end() || b == index.end())
            throw InputError("World::draw: the frame's object " + std::to_string(a == index.end() ? c.a : c.b) +
                             " is not in the world");
        std::vector<bool>&hit_a = objects[a->second].hit, &hit_b = objects[b->second].hit;
        for (const TrianglePair& p : c.result.pairs) {
            if (p.a >= hit_a.size() || p.b >= hit_b.size())
                throw InputError("World::draw: the frame's pair (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
                                 ") of objects " + std::to_string(c.a) + " and " + std::to_string(c.b) +
                                 " names a triangle their meshes lack");
            hit_a[p.a] = true;
            hit_b[p.b] = true;
        }
        segments.insert(segments.end(), c.result.segments.begin(), c.result.segments.end());
    }
    return detail::draw_on_current(impl_->context, objects, segments, options);
}

void World::debug_draw(const Frame& frame, DebugDraw& out, const DebugDrawOptions& options) const
{
    for (const ObjectResult& c : frame.collisions) {
        const auto a = impl_->objects.find(c.a), b = impl_->objects.find(c.b);
        if (a == impl_->objects.end() || b == impl_->objects.end())
            throw InputError("World::debug_draw: the frame's object " +
                             std::to_string(a == impl_->objects.end() ? c.a : c.b) + " is not in the world");
        if (c.a == c.b)
            abcd::debug_draw_self(out, a->second.view, a->second.pose, c.result, options);
        else
            abcd::debug_draw(out, a->second.view, a->second.pose, b->second.view, b->second.pose, c.result, options);
    }
}

Frame World::collide(const Options& options) { return run_frame(options, nullptr, {}); }

Frame World::collide(const Options& options, const ContactCallback& on_contact)
{
    return run_frame(options, nullptr, on_contact);
}

Frame World::collide_object(ObjectId id, const Options& options) { return collide_object(id, options, {}); }

Frame World::collide_object(ObjectId id, const Options& options, const ContactCallback& on_contact)
{
    impl_->find(id);
    const ObjectId only[] = {id};
    const Sets sets{only, {}, true};
    return run_frame(options, &sets, on_contact);
}

Frame World::collide_sets(std::span<const ObjectId> first, std::span<const ObjectId> second, const Options& options)
{
    return collide_sets(first, second, options, {});
}

Frame World::collide_sets(std::span<const ObjectId> first, std::span<const ObjectId> second, const Options& options,
                          const ContactCallback& on_contact)
{
    for (const auto set : {first, second})
        for (const ObjectId id : set) impl_->find(id);
    const Sets sets{first, second};
    return run_frame(options, &sets, on_contact);
}

Frame World::run_frame(const Options& options, const Sets* sets, const ContactCallback& on_contact)
{
    const auto start = Clock::now();
    impl_->require_idle("World::collide");
    impl_->context.require_current("World::collide");
    struct Colliding {
        bool& flag;
        explicit Colliding(bool& f) : flag(f) { flag = true; }
        ~Colliding() { flag = false; }
    } colliding(impl_->colliding);
    const detail::CallerStateGuard caller_state(impl_->context);
    options.validate();
    const PosedObjects posed(impl_->objects);
    const auto limit = static_cast<std::size_t>(options.max_queries);
    const auto flags = [&](std::span<const ObjectId> set, bool everything) {
        std::vector<bool> in(posed.ids.size(), everything);
        for (const ObjectId id : set)
            in[static_cast<std::size_t>(std::lower_bound(posed.ids.begin(), posed.ids.end(), id) - posed.ids.begin())] =
                true;
        return in;
    };
    const FrameQueries plan =
        sets ? plan_set_queries(posed, flags(sets->first, false), flags(sets->second, sets->second_is_everything),
                                limit, impl_->pair_filter)
             : plan_queries(posed, limit, impl_->pair_filter);
    Frame frame;
    frame.box_pairs = plan.box_pairs;
    frame.filtered_pairs = plan.filtered;
    const detail::Caller caller{start, posed.bytes_copied, plan.selves + plan.box_pairs - plan.queries.size(),
                                ms_since(start)};
    if (caller.queries_skipped > 0)
        log(LogLevel::Warning, std::to_string(caller.queries_skipped) + " of " +
                                   std::to_string(plan.selves + plan.box_pairs) +
                                   " queries not run (Options::max_queries): their pairs are missed");

    detail::Pipeline::ResultCallback on_result;
    if (on_contact)
        on_result = [&](std::size_t t, const Result& result) {
            return on_contact(plan.owners[t].first, plan.owners[t].second, result);
        };
    auto run = impl_->pipeline.run(plan.queries, options, caller, on_result);
    frame.stopped = run.stopped;
    for (std::size_t t = 0; t < plan.queries.size(); ++t)
        if (!run.results[t].pairs.empty())
            frame.collisions.push_back({plan.owners[t].first, plan.owners[t].second, std::move(run.results[t])});
    frame.stats = run.totals;
    return frame;
}

std::vector<ObjectVolume> World::intersection_volumes(const Frame& frame, const VolumeOptions& options)
{
    impl_->require_idle("World::intersection_volumes");
    impl_->context.require_current("World::intersection_volumes");
    const detail::CallerStateGuard caller_state(impl_->context);
    options.validate();
    std::vector<ObjectVolume> volumes;
    for (const ObjectResult& collision : frame.collisions) {
        if (collision.a == collision.b) continue;
        const auto start = Clock::now();
        const Object &a = impl_->find(collision.a), &b = impl_->find(collision.b);
        const std::string name_a = "object " + std::to_string(collision.a);
        const std::string name_b = "object " + std::to_string(collision.b);
        if (a.borrowed) validate(a.view, name_a);
        if (b.borrowed) validate(b.view, name_b);
        const detail::PosedMesh posed_a(a.view, a.pose, name_a), posed_b(b.view, b.pose, name_b);
        if (!impl_->volume) impl_->volume = std::make_unique<detail::VolumePass>();
        volumes.push_back({collision.a, collision.b,
                           detail::intersection_volume(*impl_->volume, {posed_a, a.pose, name_a},
                                                       {posed_b, b.pose, name_b}, options, impl_->closed, start)});
    }
    return volumes;
}

}  // namespace abcd
