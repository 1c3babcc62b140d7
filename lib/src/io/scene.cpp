// Scene files (docs/scenes.md): JSON read strictly, so that a misspelt key
// or a value out of range is an error rather than a silent default, then
// evaluated frame by frame from motion.hpp and tear.hpp.
#include "abcd/scene.hpp"
#include "abcd/mesh_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "abcd/error.hpp"
#include "abcd/shapes.hpp"
#include "io/motion.hpp"
#include "io/strict_json.hpp"
#include "io/tear.hpp"

namespace abcd {
namespace {

// A scene's objects, copies included: far past any kinematic scene a test
// or a benchmark needs, and small enough that a 100-byte file cannot ask for
// gigabytes (n objects in one place make n(n-1)/2 box pairs).
constexpr std::size_t kMaxObjects = 10000;
// Triangles of all objects, copies included (each copy holds its own
// current mesh): two of the largest shapes, 4096 x 4096 cloths.
constexpr std::size_t kMaxSceneTriangles = std::size_t(1) << 26;
// The file itself: far past any scene written by hand or by a script.
constexpr std::uintmax_t kMaxSceneBytes = std::uintmax_t(64) << 20;

using Json = nlohmann::json;

enum class Sign { Any, Positive, NonNegative };

// One JSON object, read key by key. done() refuses keys nobody asked for and
// names the ones that would have been read.
class Fields {
public:
    Fields(const Json& json, std::string where) : json_(json), where_(std::move(where))
    {
        if (!json_.is_object()) fail("must be a JSON object, not " + std::string(json_.type_name()));
    }

    const std::string& where() const { return where_; }
    /// Adds a label to the place errors name, e.g. the object's name.
    void label(const std::string& text) { where_ += " (" + text + ")"; }
    std::string where(const std::string& key) const { return where_ + "." + key; }

    [[noreturn]] void fail(const std::string& why) const { throw InputError(where_ + ": " + why); }
    [[noreturn]] void fail(const std::string& key, const std::string& why) const
    {
        throw InputError(where(key) + ": " + why);
    }

    const Json* find(const std::string& key)
    {
        known_.insert(key);
        const auto it = json_.find(key);
        return it == json_.end() ? nullptr : &*it;
    }

    const Json& need(const std::string& key)
    {
        const Json* j = find(key);
        if (!j) fail(key, "is required");
        return *j;
    }

    double number(const std::string& key, std::optional<double> fallback, Sign sign = Sign::Any)
    {
        const Json* j = find(key);
        if (!j) {
            if (!fallback) fail(key, "is required");
            return *fallback;
        }
        return to_number(*j, key, sign);
    }

    int integer(const std::string& key, int fallback, int least)
    {
        const Json* j = find(key);
        return j ? to_integer(*j, key, least) : fallback;
    }

    bool boolean(const std::string& key, bool fallback)
    {
        const Json* j = find(key);
        if (!j) return fallback;
        if (!j->is_boolean()) fail(key, "must be true or false, not " + j->dump());
        return j->get<bool>();
    }

    std::string text(const std::string& key, std::optional<std::string> fallback)
    {
        const Json* j = find(key);
        if (!j) {
            if (!fallback) fail(key, "is required");
            return *fallback;
        }
        if (!j->is_string()) fail(key, "must be a string, not " + j->dump());
        return j->get<std::string>();
    }

    /// `count` numbers; nullopt when the key is absent.
    std::optional<std::vector<double>> numbers(const std::string& key, std::size_t count)
    {
        const Json* j = find(key);
        if (!j) return std::nullopt;
        if (!j->is_array() || j->size() != count)
            fail(key, "must be an array of " + std::to_string(count) + " numbers, not " + j->dump());
        std::vector<double> out;
        for (const auto& v : *j) out.push_back(to_number(v, key, Sign::Any));
        return out;
    }

    glm::dvec3 vec3(const std::string& key, glm::dvec3 fallback)
    {
        const auto v = numbers(key, 3);
        return v ? glm::dvec3((*v)[0], (*v)[1], (*v)[2]) : fallback;
    }

    glm::dvec2 vec2(const std::string& key, glm::dvec2 fallback)
    {
        const auto v = numbers(key, 2);
        return v ? glm::dvec2((*v)[0], (*v)[1]) : fallback;
    }

    /// A direction, made unit length.
    template <class V>
    V unit(const std::string& key, V fallback)
    {
        V v;
        if constexpr (V::length() == 3)
            v = vec3(key, fallback);
        else
            v = vec2(key, fallback);
        if (glm::length(v) == 0.0) fail(key, "is a direction and must not be zero");
        return glm::normalize(v);
    }

    /// Two whole numbers, each at least `least`.
    std::pair<int, int> integers(const std::string& key, std::pair<int, int> fallback, int least)
    {
        const Json* j = find(key);
        if (!j) return fallback;
        if (!j->is_array() || j->size() != 2) fail(key, "must be an array of 2 whole numbers, not " + j->dump());
        return {to_integer((*j)[0], key, least), to_integer((*j)[1], key, least)};
    }

    void done() const
    {
        for (const auto& [key, value] : json_.items()) {
            if (known_.contains(key)) continue;
            std::string list;
            for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
            fail(key, "unknown key (known here: " + list + ")");
        }
    }

private:
    double to_number(const Json& j, const std::string& key, Sign sign) const
    {
        if (!j.is_number()) fail(key, "must be a number, not " + j.dump());
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail(key, "must be finite");
        if (sign == Sign::Positive && !(v > 0.0)) fail(key, j.dump() + " must be positive");
        if (sign == Sign::NonNegative && v < 0.0) fail(key, j.dump() + " must not be negative");
        return v;
    }

    int to_integer(const Json& j, const std::string& key, int least) const
    {
        if (!j.is_number_integer()) fail(key, "must be a whole number, not " + j.dump());
        const auto v = j.get<long long>();
        if (v < least) fail(key, j.dump() + " must be at least " + std::to_string(least));
        if (v > 1 << 20) fail(key, j.dump() + " is too large");
        return static_cast<int>(v);
    }

    const Json& json_;
    std::string where_;
    std::set<std::string> known_;
};

// State that decides whether an object's mesh changed between two times.
struct Key {
    std::vector<double> shape;  // deformation states and the tear front
    std::size_t topology = 0;   // tear: edges cut
    bool operator==(const Key&) const = default;
};

// An object of the scene file over time: its rest mesh and placement, what
// moves and changes it, and its mesh at the last frame evaluated.
struct AnimatedObject {
    std::string name;
    std::shared_ptr<const Mesh> rest;  // its own frame; `size` is baked in where the object deforms or tears
    detail::Placement placement;
    detail::Motion motion;
    std::vector<detail::Deformation> deformations;
    std::optional<detail::Tear> tear;
    bool self_collision = false;
    Mesh current;  // deforming or tearing objects: the mesh at the last frame evaluated

    bool changes() const { return !deformations.empty() || tear.has_value(); }

    Key key(double t) const
    {
        Key k;
        for (const auto& d : deformations) k.shape.push_back(detail::deformation_state(d, t));
        if (tear) {
            k.shape.push_back(tear->front(t));
            k.topology = tear->cut(t);
        }
        return k;
    }

    void evaluate(double t)
    {
        if (tear)
            tear->torn(t, current);
        else
            current.positions = rest->positions;
        for (const auto& d : deformations) detail::deform(d, t, current.positions);
    }
};

// Shape functions check their options too (upper bounds): their message goes
// after the scene's place.
template <class Make>
Mesh make(Fields& s, Make&& build)
{
    s.done();
    try {
        return build();
    } catch (const Error& e) {
        s.fail(e.what());
    }
}

Mesh read_shape(Fields& s)
{
    const std::string type = s.text("type", std::nullopt);
    if (type == "ground") {
        GroundOptions o;
        const auto size = s.vec2("size", {o.size_x, o.size_z});
        const auto cells = s.integers("cells", {o.cells_x, o.cells_z}, 1);
        o.size_x = size.x, o.size_z = size.y, o.cells_x = cells.first, o.cells_z = cells.second;
        return make(s, [&] { return ground_grid(o); });
    } else if (type == "cloth") {
        ClothOptions o;
        const auto size = s.vec2("size", {o.size_x, o.size_z});
        const auto vertices = s.integers("vertices", {o.vertices_x, o.vertices_z}, 2);
        o.size_x = size.x, o.size_z = size.y, o.vertices_x = vertices.first, o.vertices_z = vertices.second;
        return make(s, [&] { return cloth_patch(o); });
    } else if (type == "sphere") {
        SphereOptions o;
        o.radius = s.number("radius", o.radius, Sign::Positive);
        o.rings = s.integer("rings", o.rings, 2);
        o.segments = s.integer("segments", o.segments, 3);
        return make(s, [&] { return uv_sphere(o); });
    } else if (type == "capsule") {
        CapsuleOptions o;
        o.radius = s.number("radius", o.radius, Sign::Positive);
        o.length = s.number("length", o.length, Sign::Positive);
        o.segments = s.integer("segments", o.segments, 3);
        o.cap_rings = s.integer("cap_rings", o.cap_rings, 1);
        o.body_rings = s.integer("body_rings", o.body_rings, 1);
        return make(s, [&] { return capsule(o); });
    } else if (type == "spike") {
        SpikeOptions o;
        o.radius = s.number("radius", o.radius, Sign::Positive);
        o.height = s.number("height", o.height, Sign::Positive);
        o.segments = s.integer("segments", o.segments, 3);
        o.rings = s.integer("rings", o.rings, 1);
        return make(s, [&] { return spike(o); });
    }
    s.fail("type", "unknown shape '" + type + "' (ground, cloth, sphere, capsule, spike)");
}

detail::Motion read_motion(Fields& m)
{
    const std::string type = m.text("type", std::nullopt);
    detail::Motion motion;
    if (type == "static") {
        motion.kind = detail::Static{};
    } else if (type == "falling") {
        detail::Falling f;
        f.height = m.number("height", f.height, Sign::NonNegative);
        f.gravity = m.number("gravity", f.gravity, Sign::Positive);
        f.spin = m.number("spin", f.spin);
        f.spin_axis = m.unit("spin_axis", f.spin_axis);
        motion.kind = f;
    } else if (type == "rotating") {
        detail::Rotating r;
        r.axis = m.unit("axis", r.axis);
        r.speed = m.number("speed", std::nullopt);
        if (m.find("centre")) r.centre = m.vec3("centre", {});
        motion.kind = r;
    } else if (type == "linear") {
        detail::Linear l;
        const auto v = m.numbers("velocity", 3);
        if (!v) m.fail("velocity", "is required");
        l.velocity = {(*v)[0], (*v)[1], (*v)[2]};
        l.duration = m.number("duration", l.duration, Sign::NonNegative);
        motion.kind = l;
    } else {
        m.fail("type", "unknown motion '" + type + "' (static, falling, rotating, linear)");
    }
    if (type != "static") motion.start = m.number("start", 0.0);
    m.done();
    return motion;
}

detail::Deformation read_deformation(Fields& d)
{
    const std::string type = d.text("type", std::nullopt);
    detail::Deformation deformation;
    if (type == "sine") {
        detail::Sine s;
        s.amplitude = d.number("amplitude", std::nullopt);
        s.wavelength = d.number("wavelength", std::nullopt, Sign::Positive);
        s.speed = d.number("speed", s.speed);
        s.direction = d.unit("direction", s.direction);
        s.along = d.unit("along", s.along);
        deformation.kind = s;
    } else if (type == "fold") {
        detail::Fold f;
        f.point = d.vec2("point", f.point);
        f.towards = d.unit("towards", f.towards);
        f.radius = d.number("radius", f.radius, Sign::NonNegative);
        f.from = d.number("from", f.from);
        f.to = d.number("to", f.to);
        f.speed = d.number("speed", f.speed, Sign::Positive);
        deformation.kind = f;
    } else {
        d.fail("type", "unknown deformation '" + type + "' (sine, fold)");
    }
    deformation.start = d.number("start", 0.0);
    d.done();
    return deformation;
}

detail::TearLine read_tear(Fields& f)
{
    detail::TearLine line;
    const auto from = f.numbers("from", 2), to = f.numbers("to", 2);
    if (!from) f.fail("from", "is required");
    if (!to) f.fail("to", "is required");
    line.from = {(*from)[0], (*from)[1]};
    line.to = {(*to)[0], (*to)[1]};
    if (line.from == line.to) f.fail("to", "is where the tear starts: a tear needs a line");
    line.speed = f.number("speed", std::nullopt, Sign::Positive);
    line.start = f.number("start", line.start);
    line.opening = f.number("opening", line.opening, Sign::NonNegative);
    line.band = f.number("band", line.band, Sign::Positive);
    if (line.band <= line.opening) f.fail("band", "must be wider than the opening (or triangles would fold over)");
    f.done();
    return line;
}

// `size` is the bounding box's diagonal and the box's centre goes to
// `position`. The order of the computation (in doubles: per-coordinate min
// and max, the scale as size over the diagonal's length, the centre as the
// midpoint) is part of the contract: a scene's pose must equal, bit for bit,
// one built independently from the same box by the same formulas, and tests
// compare the two exactly.
void fit(const Mesh& mesh, double size, detail::Placement& placement)
{
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const auto& p : mesh.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    placement.scale = size / glm::length(hi - lo);
    placement.centre = (lo + hi) * 0.5;
}

// `size`, `position` and `rotation`; true where `size` scaled the mesh.
bool read_placement(Fields& named, const Mesh& rest, detail::Placement& placement)
{
    const bool sized = named.find("size") != nullptr;
    if (sized) fit(rest, named.number("size", std::nullopt, Sign::Positive), placement);
    placement.position = named.vec3("position", glm::dvec3(0.0));
    if (const auto r = named.numbers("rotation", 4)) {
        const glm::dvec3 axis((*r)[1], (*r)[2], (*r)[3]);
        if (glm::length(axis) == 0.0) named.fail("rotation", "the axis (the last three numbers) is zero");
        const glm::dvec3 u = glm::normalize(axis);
        placement.rotation = glm::dvec4((*r)[0], u.x, u.y, u.z);
    }
    return sized;
}

// `deform` is one deformation or an array of them; errors name the entry.
std::vector<detail::Deformation> read_deformations(Fields& named)
{
    std::vector<detail::Deformation> out;
    if (const Json* d = named.find("deform")) {
        const std::vector<Json> list = d->is_array() ? d->get<std::vector<Json>>() : std::vector<Json>{*d};
        for (std::size_t k = 0; k < list.size(); ++k) {
            std::string where = named.where("deform");
            if (d->is_array()) where.append("[").append(std::to_string(k)).append("]");
            Fields f(list[k], where);
            out.push_back(read_deformation(f));
        }
    }
    return out;
}

// An entry's `copies`: each copy is `step` further on and starts `delay`
// later than the one before.
struct Copies {
    int count = 1;
    glm::dvec3 step{0.0};
    double delay = 0.0;
};

// `objects` is how many the scene has so far, which kMaxObjects bounds.
Copies read_copies(Fields& named, std::size_t objects)
{
    Copies copies;
    if (const Json* c = named.find("copies")) {
        Fields f(*c, named.where("copies"));
        if (!f.find("count")) f.fail("count", "is required");
        copies.count = f.integer("count", 1, 1);
        if (objects + static_cast<std::size_t>(copies.count) > kMaxObjects)
            f.fail("count", std::to_string(copies.count) + " copies would make more than " +
                                std::to_string(kMaxObjects) + " objects in the scene");
        copies.step = f.vec3("step", copies.step);
        copies.delay = f.number("delay", copies.delay);
        f.done();
    }
    return copies;
}

// A deforming or tearing object moves its own vertices: `size` goes
// into them so that amplitudes and lines are in metres.
void bake_size(AnimatedObject& object)
{
    Mesh baked = *object.rest;
    for (auto& p : baked.positions) p = glm::vec3((glm::dvec3(p) - object.placement.centre) * object.placement.scale);
    object.rest = std::make_shared<const Mesh>(std::move(baked));
    object.placement.scale = 1.0;
    object.placement.centre = glm::dvec3(0.0);
}

// The entry's objects: one, or `copies.count` named name[i]; a tear is made
// for each copy's own start.
void add_copies(const AnimatedObject& object, const std::optional<detail::TearLine>& tear, const Copies& copies,
                std::vector<AnimatedObject>& out)
{
    for (int i = 0; i < copies.count; ++i) {
        AnimatedObject copy = object;
        if (copies.count > 1) copy.name.append("[").append(std::to_string(i)).append("]");
        copy.placement.position += copies.step * double(i);
        const double later = copies.delay * i;
        copy.motion.start += later;
        for (auto& d : copy.deformations) d.start += later;
        if (tear) {
            detail::TearLine line = *tear;
            line.start += later;
            copy.tear.emplace(*copy.rest, line);
        }
        out.push_back(std::move(copy));
    }
}

struct Loader {
    std::filesystem::path directory;
    std::map<std::filesystem::path, std::shared_ptr<const Mesh>> files;
    std::size_t triangles = 0;  ///< of the objects so far, copies included

    std::shared_ptr<const Mesh> mesh_file(Fields& o, const std::string& name)
    {
        std::filesystem::path path = directory / name;
        std::error_code ignored;
        const auto canonical = std::filesystem::weakly_canonical(path, ignored);
        if (!canonical.empty()) path = canonical;
        auto& cached = files[path];
        if (!cached) {
            try {
                cached = std::make_shared<const Mesh>(load_mesh(path));
            } catch (const Error& e) {
                files.erase(path);
                o.fail("mesh", e.what());
            }
        }
        return cached;
    }

    // An object is made of a mesh file or of a shape, never both.
    std::shared_ptr<const Mesh> rest_mesh(Fields& named)
    {
        const Json* mesh = named.find("mesh");
        const Json* shape = named.find("shape");
        if (mesh && shape) named.fail("has both a mesh and a shape: one of them");
        if (!mesh && !shape) named.fail("needs a mesh (a file) or a shape");
        if (mesh) return mesh_file(named, named.text("mesh", std::nullopt));
        Fields s(*shape, named.where("shape"));
        return std::make_shared<const Mesh>(read_shape(s));
    }

    /// One object entry: one object, or `copies.count` of them.
    void read(const Json& json, std::size_t index, std::vector<AnimatedObject>& out)
    {
        Fields named(json, "objects[" + std::to_string(index) + "]");
        AnimatedObject object;
        object.name = named.text("name", "object " + std::to_string(index));
        named.label(object.name);
        object.rest = rest_mesh(named);
        const bool sized = read_placement(named, *object.rest, object.placement);
        object.self_collision = named.boolean("self_collision", false);
        if (const Json* m = named.find("motion")) {
            Fields f(*m, named.where("motion"));
            object.motion = read_motion(f);
        }
        object.deformations = read_deformations(named);
        std::optional<detail::TearLine> tear;
        if (const Json* t = named.find("tear")) {
            Fields f(*t, named.where("tear"));
            tear = read_tear(f);
        }
        const Copies copies = read_copies(named, out.size());
        named.done();
        // Before any copy is made.
        const std::size_t more = object.rest->triangles.size() * static_cast<std::size_t>(copies.count);
        if (more > kMaxSceneTriangles - triangles)
            named.fail("would bring the scene to " + std::to_string(triangles + more) + " triangles, more than " +
                       std::to_string(kMaxSceneTriangles));
        triangles += more;

        if ((!object.deformations.empty() || tear) && sized) bake_size(object);
        object.current.triangles = object.rest->triangles;
        add_copies(object, tear, copies, out);
    }
};

}  // namespace

struct Scene::Impl {
    std::string name, description;
    int frames = 60;
    double dt = 1.0 / 60.0;
    std::vector<AnimatedObject> objects;
    std::vector<SceneObject> current;

    // What apply() last gave `world`.
    const World* world = nullptr;
    std::vector<ObjectId> ids;
    std::vector<Pose> poses;
    std::vector<Key> keys;

    std::span<const SceneObject> frame(int f)
    {
        if (f < 0) throw InputError("scene '" + name + "': frame " + std::to_string(f) + " is negative");
        const double t = f * dt, before = (f - 1) * dt;
        for (std::size_t i = 0; i < objects.size(); ++i) {
            AnimatedObject& o = objects[i];
            SceneObject& out = current[i];
            out.pose = detail::pose_at(o.motion, o.placement, t);
            if (o.changes()) {
                o.evaluate(t);
                out.mesh = o.current;
            } else {
                out.mesh = *o.rest;
            }
            if (f == 0) {
                out.deformed = out.retopologized = true;
            } else {
                const Key now = o.key(t), then = o.key(before);
                out.deformed = now.shape != then.shape || now.topology != then.topology;
                out.retopologized = now.topology != then.topology;
            }
        }
        return current;
    }
};

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Scene Scene::load(const std::filesystem::path& file)
{
    const std::string prefix = "scene '" + file.string() + "': ";
    std::error_code ignored;
    if (std::filesystem::is_directory(file, ignored)) throw InputError(prefix + "is a directory, not a scene file");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(prefix + "cannot open it (" + std::strerror(errno) + ")");
    std::string text;
    if (const auto size = std::filesystem::file_size(file, ignored); !ignored && size > kMaxSceneBytes)
        throw InputError(prefix + "is " + std::to_string(size) + " bytes, more than a scene may be (" +
                         std::to_string(kMaxSceneBytes) + ")");
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(prefix + "cannot read it (" + std::strerror(errno) + ")");
    Json root;
    try {
        root = detail::parse_strict_json(text);
    } catch (const InputError& e) {
        throw InputError(prefix + "not valid JSON: " + e.what());
    }
    auto impl = std::make_unique<Impl>();
    try {
        Fields top(root, "scene");
        impl->name = top.text("name", file.stem().string());
        impl->description = top.text("description", "");
        impl->frames = top.integer("frames", impl->frames, 1);
        impl->dt = top.number("dt", impl->dt, Sign::Positive);
        const Json& objects = top.need("objects");
        if (!objects.is_array() || objects.empty()) top.fail("objects", "must be a non-empty array of objects");
        Loader loader{file.parent_path(), {}};
        for (std::size_t i = 0; i < objects.size(); ++i) loader.read(objects[i], i, impl->objects);
        top.done();
    } catch (const Error& e) {
        throw InputError(prefix + e.what());
    } catch (const Json::exception& e) {
        throw InputError(prefix + e.what());
    }
    impl->current.resize(impl->objects.size());
    for (std::size_t i = 0; i < impl->objects.size(); ++i) {
        impl->current[i].name = impl->objects[i].name;
        impl->current[i].self_collision = impl->objects[i].self_collision;
    }
    return Scene(std::move(impl));
}

const std::string& Scene::name() const { return impl_->name; }
const std::string& Scene::description() const { return impl_->description; }
int Scene::frames() const { return impl_->frames; }
double Scene::dt() const { return impl_->dt; }
std::size_t Scene::size() const { return impl_->objects.size(); }

std::span<const SceneObject> Scene::frame(int f) { return impl_->frame(f); }

void Scene::apply(int f, World& world)
{
    Impl& s = *impl_;
    const auto objects = s.frame(f);
    const double t = f * s.dt;
    if (s.world != &world) {
        s.ids.clear();
        s.poses.clear();
        s.keys.clear();
        for (std::size_t i = 0; i < objects.size(); ++i) {
            const SceneObject& o = objects[i];
            s.ids.push_back(world.add(Mesh{{o.mesh.positions.begin(), o.mesh.positions.end()},
                                           {o.mesh.triangles.begin(), o.mesh.triangles.end()}},
                                      o.pose, o.self_collision));
            s.poses.push_back(o.pose);
            s.keys.push_back(s.objects[i].key(t));
        }
        s.world = &world;
        return;
    }
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const SceneObject& o = objects[i];
        const ObjectId id = s.ids[i];
        if (o.pose != s.poses[i]) world.set_pose(id, o.pose);
        Key key = s.objects[i].key(t);
        if (key.topology != s.keys[i].topology) {
            world.set_mesh(id, Mesh{{o.mesh.positions.begin(), o.mesh.positions.end()},
                                    {o.mesh.triangles.begin(), o.mesh.triangles.end()}});
        } else if (key.shape != s.keys[i].shape) {
            world.set_positions(id, o.mesh.positions);
        }
        s.poses[i] = o.pose;
        s.keys[i] = std::move(key);
    }
}

}  // namespace abcd
