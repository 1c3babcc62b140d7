// The extension `abcd._abcd`: Context, Detector, World, load_mesh and the
// library's errors, over NumPy arrays (docs/python.md). The package
// `abcd` (python/abcd/__init__.py) wraps it with typed signatures and the
// call forms Python allows and C++ does not (mesh objects, poses left out).
//
// Meshes come in as (n, 3) vertex and (m, 3) index arrays. Where an array's
// layout is one the library reads in place it is passed without a copy;
// otherwise it is converted once, and the result's stats say how many bytes
// that took ("python_bytes_copied"). Results come back as NumPy arrays over
// the library's own vectors (no copy either): the arrays keep the C++ result
// alive. Queries run with the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/options.hpp"
#include "abcd/picture.hpp"
#include "abcd/result.hpp"
#include "abcd/version.hpp"
#include "abcd/volume.hpp"
#include "abcd/world.hpp"

namespace py = pybind11;

namespace {

// Types whose only purpose is their name in the signatures, which stubgen
// turns into the package's _abcd.pyi: a NumPy array of a known dtype, and
// any Python object (an option's value).
template <typename T>
struct NDArray : py::array {
    explicit NDArray(py::array a) : py::array(std::move(a)) {}
};
struct AnyObject : py::object {
    explicit AnyObject(py::object o) : py::object(std::move(o)) {}
};

}  // namespace

namespace pybind11::detail {
template <typename T>
struct handle_type_name<NDArray<T>> {
    static constexpr auto name = const_name("numpy.typing.NDArray[") + npy_format_descriptor<T>::name + const_name("]");
};
template <>
struct handle_type_name<AnyObject> {
    static constexpr auto name = const_name("typing.Any");
};
}  // namespace pybind11::detail

namespace {

// How errors name an argument, as Python's own TypeErrors do.
std::string argument(const char* function, const char* name)
{
    return std::string(function) + "(): argument '" + name + "'";
}

// --- meshes from NumPy arrays ------------------------------------------------

std::string shape_of(const py::array& a)
{
    std::string out = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
    return out + (a.ndim() == 1 ? ",)" : ")");
}

// An (n, 3) array of `what` (vertices or triangles), else abcd.InputError.
// `made`: the bytes of the array NumPy made where `object` was not one (a list).
py::array rows_of_three(py::handle object, const std::string& name, const char* what, std::size_t& made)
{
    py::array a = py::array::ensure(object);
    made = a && !py::isinstance<py::array>(object) ? static_cast<std::size_t>(a.nbytes()) : 0;
    if (!a) throw abcd::InputError(name + " must be an array of " + what + ", shape (n, 3)");
    if (a.ndim() != 2 || a.shape(1) != 3)
        throw abcd::InputError(name + " must have shape (n, 3) (one row of three per " +
                               std::string(what).substr(0, std::strlen(what) - 1) + "), got " + shape_of(a));
    return a;
}

// The byte stride between rows where `a` holds rows of three consecutive
// `T` (the column stride T's size, rows forward and not overlapping, native
// byte order): what PositionArray and TriangleArray read in place, with any
// row stride (a column slice of a wider array, an interleaved buffer).
// 0 where the layout does not fit.
template <typename T>
std::size_t row_stride(const py::array& a)
{
    if (!a.dtype().is(py::dtype::of<T>())) return 0;
    if (a.shape(0) == 0) return 3 * sizeof(T);
    if (a.strides(1) != static_cast<py::ssize_t>(sizeof(T))) return 0;
    // One row: any stride reads it. Otherwise forward, and at least a row
    // apart: stride 0 would mean "packed" to the library, and a broadcast
    // (stride 0) or reversed array is not a plain table of rows.
    if (a.shape(0) == 1) return 3 * sizeof(T);
    if (a.strides(0) < static_cast<py::ssize_t>(3 * sizeof(T))) return 0;
    return static_cast<std::size_t>(a.strides(0));
}

// Vertex positions: float32 or float64 rows are read in place (any row
// stride); other real arrays (integers, float16, a byte-swapped or reversed
// array, lists) are converted once, to float64.
struct PositionInput {
    py::array keep;  // the array `array` points into, referenced until the query returns
    abcd::PositionArray array;
    std::size_t bytes_copied = 0;
};

PositionInput positions_of(py::handle object, const std::string& name)
{
    PositionInput in;
    py::array a = rows_of_three(object, name, "vertices", in.bytes_copied);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw abcd::InputError(name + " must hold real numbers, got dtype " + py::str(a.dtype()).cast<std::string>());
    const auto n = static_cast<std::size_t>(a.shape(0));
    if (const std::size_t stride = row_stride<float>(a)) {
        in.array = abcd::PositionArray(static_cast<const float*>(a.data()), n, stride);
    } else if (const std::size_t stride64 = row_stride<double>(a)) {
        in.array = abcd::PositionArray(static_cast<const double*>(a.data()), n, stride64);
    } else {
        a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
        if (!a) throw abcd::InputError(name + " cannot be converted to float64 rows");
        in.bytes_copied += static_cast<std::size_t>(a.nbytes());
        in.array = abcd::PositionArray(static_cast<const double*>(a.data()), n);
    }
    in.keep = a;
    return in;
}

// Triangle indices: uint32 and uint16 rows are read in place (any row
// stride), and so are int32 and int16 ones whose values are all
// non-negative (the same bits); others are converted to uint32 after a check
// that every index fits, so that a negative or huge index is refused as
// itself instead of wrapping to another vertex.
struct TriangleInput {
    py::array keep;
    abcd::TriangleArray array;
    std::size_t bytes_copied = 0;
};

TriangleInput triangles_of(py::handle object, const std::string& name)
{
    TriangleInput in;
    py::array a = rows_of_three(object, name, "triangles", in.bytes_copied);
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u')
        throw abcd::InputError(name + " must hold integer vertex indices, got dtype " +
                               py::str(a.dtype()).cast<std::string>());
    if (kind == 'i' || a.dtype().itemsize() > 4) {
        if (a.size() > 0) {
            // Python integers: exact for every NumPy integer type.
            const py::object lo = a.attr("min")(), hi = a.attr("max")();
            if (lo < py::int_(0))
                throw abcd::InputError(name + " holds the index " + py::repr(lo).cast<std::string>() +
                                       ": vertex indices are 0 or more");
            if (hi > py::int_(UINT32_MAX))
                throw abcd::InputError(name + " holds the index " + py::repr(hi).cast<std::string>() +
                                       ": vertex indices are 32-bit");
        }
    }
    const auto m = static_cast<std::size_t>(a.shape(0));
    // Signed ones, checked non-negative above, have the unsigned type's bits.
    std::size_t stride = 0;
    if ((stride = row_stride<std::uint32_t>(a)) || (stride = row_stride<std::int32_t>(a))) {
        in.array = abcd::TriangleArray(static_cast<const std::uint32_t*>(a.data()), m, stride);
    } else if ((stride = row_stride<std::uint16_t>(a)) || (stride = row_stride<std::int16_t>(a))) {
        in.array = abcd::TriangleArray(static_cast<const std::uint16_t*>(a.data()), m, stride);
    } else {
        a = py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>::ensure(a);
        if (!a) throw abcd::InputError(name + " cannot be converted to uint32 rows");
        in.bytes_copied += static_cast<std::size_t>(a.nbytes());
        in.array = abcd::TriangleArray(static_cast<const std::uint32_t*>(a.data()), m);
    }
    in.keep = a;
    return in;
}

struct MeshInput {
    PositionInput positions;
    TriangleInput triangles;
    abcd::MeshArrays arrays() const { return {positions.array, triangles.array}; }
    std::size_t bytes_copied() const { return positions.bytes_copied + triangles.bytes_copied; }
};

MeshInput mesh_of(py::handle vertices, py::handle triangles, const std::string& v, const std::string& t)
{
    return {positions_of(vertices, v), triangles_of(triangles, t)};
}

// A mesh given as the arguments `vertices` and `triangles` of `function`.
MeshInput mesh_arguments(py::handle vertices, py::handle triangles, const char* function)
{
    return mesh_of(vertices, triangles, argument(function, "vertices"), argument(function, "triangles"));
}

// add_view and set_view promise that writing into the arrays deforms the
// object: a layout the library cannot read in place would be read from a
// private copy, so it is refused, naming the argument and the way out.
MeshInput in_place(MeshInput in, const char* method)
{
    const auto refuse = [method](const char* name, const char* fits) {
        throw abcd::InputError(argument(method, name) + ": World." + method +
                               " reads the array in place, and this one would be converted (so that writing into it "
                               "would not reach the object): pass " +
                               fits + " rows in native byte order (e.g. .astype(...)), or use World.add to copy it");
    };
    if (in.positions.bytes_copied > 0) refuse("vertices", "a float32 or float64 array of (n, 3)");
    if (in.triangles.bytes_copied > 0) refuse("triangles", "a uint32, int32, uint16 or int16 array of (m, 3)");
    return in;
}

// A pose: a 4x4 array, a math matrix indexed pose[row][col] as NumPy prints
// it (translation in the last column). glm is column-major: m[col][row].
// None is the identity.
abcd::Pose pose_of(py::handle object, const std::string& name)
{
    if (object.is_none()) return abcd::Pose(1.0);
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
    if (!a) throw abcd::InputError(name + " must be a 4x4 array of numbers");
    if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
        throw abcd::InputError(name + " must have shape (4, 4), got " + shape_of(a));
    abcd::Pose pose;
    const auto m = a.unchecked<2>();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) pose[col][row] = m(row, col);
    return pose;
}

// --- options ---------------------------------------------------------------

// The value among `words` (in enum order), else abcd.InputError listing them.
std::size_t word_of(py::handle value, const std::string& option, std::span<const char* const> words)
{
    const std::string text = py::str(value);
    for (std::size_t i = 0; i < words.size(); ++i)
        if (text == words[i]) return i;
    std::string list;
    for (std::size_t i = 0; i < words.size(); ++i) list += (i ? ", '" : "'") + std::string(words[i]) + "'";
    throw abcd::InputError(option + "='" + text + "' is not one of " + list);
}

std::optional<double> optional_of(py::handle value)
{
    return value.is_none() ? std::nullopt : std::optional<double>(value.cast<double>());
}

// A point (3,) of real numbers, or None (unset).
std::optional<glm::dvec3> point_of(py::handle value, const std::string& option)
{
    if (value.is_none()) return std::nullopt;
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 1 || a.shape(0) != 3) throw abcd::InputError(option + " must be 3 numbers or None");
    return glm::dvec3(a.at(0), a.at(1), a.at(2));
}

py::array vector_out(const glm::dvec3& v)
{
    py::array_t<double> out(3);
    std::memcpy(out.mutable_data(), &v.x, 3 * sizeof(double));
    return out;
}

// An option of abcd.Options or abcd.VolumeOptions: how to set it from a
// Python value and how to read it back.
template <class S>
struct OptionField {
    std::function<void(S&, py::handle)> set;
    std::function<py::object(const S&)> get;
};

// Every option of S's table by its name (S::for_each_option), in name order:
// `what` ("option", "volume option") is how errors call one.
template <class S>
const std::map<std::string, OptionField<S>>& option_fields(const char* what)
{
    static const std::map<std::string, OptionField<S>> fields = [what] {
        std::map<std::string, OptionField<S>> out;
        S::for_each_option([&](const auto& row) {
            using Row = std::remove_cvref_t<decltype(row)>;
            const auto member = row.member;
            const auto words = row.words;
            const std::string option = std::string(what) + " " + row.name;
            OptionField<S>& field = out[row.name];
            using T = std::remove_cvref_t<decltype(std::declval<S&>().*member)>;
            if constexpr (Row::kind == abcd::OptionKind::Word) {
                field.set = [=](S& o, py::handle v) { o.*member = static_cast<T>(word_of(v, option, words)); };
                field.get = [=](const S& o) -> py::object {
                    return py::str(words[static_cast<std::size_t>(o.*member)]);
                };
            } else if constexpr (Row::kind == abcd::OptionKind::MaybeNumber) {
                field.set = [=](S& o, py::handle v) { o.*member = optional_of(v); };
                field.get = [=](const S& o) -> py::object {
                    return o.*member ? py::object(py::float_(*(o.*member))) : py::object(py::none());
                };
            } else if constexpr (Row::kind == abcd::OptionKind::MaybePoint) {
                field.set = [=](S& o, py::handle v) { o.*member = point_of(v, option); };
                field.get = [=](const S& o) -> py::object {
                    return o.*member ? py::object(vector_out(*(o.*member))) : py::object(py::none());
                };
            } else {
                field.set = [=](S& o, py::handle v) { o.*member = v.cast<T>(); };
                field.get = [=](const S& o) -> py::object { return py::cast(o.*member); };
            }
        });
        return out;
    }();
    return fields;
}

template <class S>
void set_option(S& options, const char* what, const std::string& name, py::handle value)
{
    const auto& fields = option_fields<S>(what);
    const auto it = fields.find(name);
    if (it == fields.end()) {
        std::string names;
        for (const auto& [known, field] : fields) names += (names.empty() ? "" : ", ") + known;
        throw py::type_error("unknown " + std::string(what) + " '" + name + "' (the " + what + "s: " + names + ")");
    }
    try {
        it->second.set(options, value);
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(what) + " " + name + " cannot be " + py::repr(value).cast<std::string>());
    }
}

// Options from keyword arguments, over a base (an abcd.Options or defaults);
// validated here so that a bad value is refused before any work.
template <class S>
S options_of(const char* what, const std::optional<S>& base, const py::kwargs& kwargs)
{
    S options = base.value_or(S{});
    for (const auto& [key, value] : kwargs) set_option(options, what, py::cast<std::string>(key), value);
    options.validate();
    return options;
}

abcd::Options options_of(const std::optional<abcd::Options>& base, const py::kwargs& kwargs)
{
    return options_of("option", base, kwargs);
}

abcd::VolumeOptions volume_options_of(const std::optional<abcd::VolumeOptions>& base, const py::kwargs& kwargs)
{
    return options_of("volume option", base, kwargs);
}

// abcd.Options and abcd.VolumeOptions: construction by keyword, attributes,
// as_dict and repr, all from the table; `what` as for option_fields.
template <class S>
void define_options(py::class_<S>& c, const char* what, const std::string& python_name)
{
    c.def(py::init([what](const py::kwargs& kwargs) { return options_of<S>(what, std::nullopt, kwargs); }))
        .def("__getattr__",
             [what, python_name](const S& o, const std::string& name) {
                 const auto& fields = option_fields<S>(what);
                 const auto it = fields.find(name);
                 if (it == fields.end()) throw py::attribute_error(python_name + " has no option '" + name + "'");
                 return AnyObject(it->second.get(o));
             })
        .def("__setattr__",
             [what](S& o, const std::string& name, py::object value) {
                 S changed = o;
                 set_option(changed, what, name, value);
                 changed.validate();
                 o = changed;
             })
        .def("as_dict",
             [what](const S& o) {
                 py::dict d;
                 for (const auto& [name, field] : option_fields<S>(what)) d[py::str(name)] = field.get(o);
                 return d;
             })
        .def("__repr__", [what, python_name](const S& o) {
            std::string out = python_name + "(";
            bool first = true;
            for (const auto& [name, field] : option_fields<S>(what)) {
                out += (first ? "" : ", ") + name + "=" + py::cast<std::string>(py::repr(field.get(o)));
                first = false;
            }
            return out + ")";
        });
}

// --- results -----------------------------------------------------------------

// The names of collide --json's "stats": both come from abcd::for_each_field.
py::dict stats_dict(const abcd::Stats& s, const abcd::Options& o)
{
    py::dict d;
    d["abuffer"] = abcd::name(o.abuffer);
    d["reduction"] = abcd::name(o.reduction);
    abcd::for_each_field(s, [&](const char* name, auto value) { d[name] = value; });
    return d;
}

// What Python sees of an abcd::Result: arrays over its vectors, which the
// arrays' base (a capsule owning the Result) keeps alive.
struct PyResult {
    std::shared_ptr<const abcd::Result> owner;  // what the arrays view, for drawing it
    py::array pairs;                            // (n, 2) uint32
    py::array segments;                         // (n, 2, 3) float64
    py::array normals;                          // (n, 2, 3) float64 with Options::normals, else (0, 2, 3)
    py::dict stats;
};

template <typename T, typename Owner>
py::array view_of(const std::shared_ptr<Owner>& owner, const T* data, std::vector<py::ssize_t> shape,
                  std::vector<py::ssize_t> strides, const py::dtype& dtype)
{
    if (shape[0] == 0) return py::array(dtype, shape);  // no data to point at
    // The capsule holds a reference to the shared result for the array's life.
    auto* hold = new std::shared_ptr<Owner>(owner);
    py::capsule base(hold, [](void* p) { delete static_cast<std::shared_ptr<Owner>*>(p); });
    return py::array(dtype, shape, strides, data, base);
}

PyResult to_python(abcd::Result&& result, const abcd::Options& options, std::size_t bytes_copied)
{
    auto owner = std::make_shared<abcd::Result>(std::move(result));
    const auto n = static_cast<py::ssize_t>(owner->pairs.size());
    static_assert(sizeof(abcd::TrianglePair) == 2 * sizeof(std::uint32_t));
    static_assert(sizeof(abcd::Segment) == 6 * sizeof(double));
    static_assert(sizeof(abcd::ContactNormals) == 6 * sizeof(double));
    PyResult out;
    out.owner = owner;
    out.pairs = view_of(owner, owner->pairs.data(), {n, 2}, {sizeof(abcd::TrianglePair), sizeof(std::uint32_t)},
                        py::dtype::of<std::uint32_t>());
    out.segments = view_of(owner, owner->segments.data(), {n, 2, 3},
                           {sizeof(abcd::Segment), sizeof(glm::dvec3), sizeof(double)}, py::dtype::of<double>());
    out.normals = view_of(owner, owner->normals.data(), {static_cast<py::ssize_t>(owner->normals.size()), 2, 3},
                          {sizeof(abcd::ContactNormals), sizeof(glm::dvec3), sizeof(double)}, py::dtype::of<double>());
    out.stats = stats_dict(owner->stats, options);
    out.stats["python_bytes_copied"] = bytes_copied;
    return out;
}

// What Python sees of an abcd::VolumeResult: the gradients as arrays over
// its vectors (kept alive as PyResult's are), the rest as values.
struct PyWrench {
    py::array force, torque;  // (3,) float64 each
};

struct PyVolumeResult {
    double volume, lower, upper;
    py::array gradient_a, gradient_b;  // (n, 3) float64 a mesh, (0, 3) with gradient off
    PyWrench wrench_a, wrench_b;
    py::object roi;  // (2, 3) float64, min then max; None where the boxes do not overlap
    py::dict stats;
};

PyVolumeResult volume_to_python(abcd::VolumeResult&& result, std::size_t bytes_copied)
{
    auto owner = std::make_shared<abcd::VolumeResult>(std::move(result));
    static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
    const auto rows = [&](const std::vector<glm::dvec3>& g) {
        return view_of(owner, g.data(), {static_cast<py::ssize_t>(g.size()), 3}, {sizeof(glm::dvec3), sizeof(double)},
                       py::dtype::of<double>());
    };
    const auto wrench = [](const abcd::Wrench& w) { return PyWrench{vector_out(w.force), vector_out(w.torque)}; };
    py::object roi = py::none();
    if (owner->roi) {
        py::array_t<double> box({py::ssize_t(2), py::ssize_t(3)});
        std::memcpy(box.mutable_data(), &owner->roi->min.x, 3 * sizeof(double));
        std::memcpy(box.mutable_data() + 3, &owner->roi->max.x, 3 * sizeof(double));
        roi = box;
    }
    py::dict stats;
    abcd::for_each_field(owner->stats, [&](const char* name, auto value) { stats[name] = value; });
    stats["python_bytes_copied"] = bytes_copied;
    return {owner->volume,
            owner->lower,
            owner->upper,
            rows(owner->gradient_a),
            rows(owner->gradient_b),
            wrench(owner->wrench_a),
            wrench(owner->wrench_b),
            roi,
            stats};
}

// --- World ------------------------------------------------------------------

struct PyObjectResult {
    abcd::ObjectId a, b;
    PyResult result;
};

struct PyObjectVolume {
    abcd::ObjectId a, b;
    PyVolumeResult result;
};

struct PyFrame {
    std::vector<PyObjectResult> collisions;
    std::size_t box_pairs, filtered_pairs;
    bool stopped;
    py::dict stats;
};

// A World and what Python keeps for it: the arrays of add_view objects
// (referenced while the world reads them), each object's user data, and the
// first exception a pair filter raised during a frame.
struct PyWorld {
    abcd::World world;
    // collide() releases the GIL: a change from another thread (or from
    // the pair filter, which takes the GIL back) would race with it. Every
    // change checks this under the GIL; collide() sets it under the GIL.
    bool colliding = false;
    void require_idle(const char* what) const
    {
        if (colliding)
            throw abcd::Error(std::string("World.") + what +
                              " while World.collide() runs (on another thread or in its pair filter): the world "
                              "cannot change while it collides");
    }
    std::map<abcd::ObjectId, MeshInput> views;
    std::map<abcd::ObjectId, py::object> user_data;
    std::shared_ptr<std::optional<py::error_already_set>> filter_error =
        std::make_shared<std::optional<py::error_already_set>>();
    explicit PyWorld(const abcd::Context& context) : world(context) {}
};

std::vector<glm::vec3> float_positions(const abcd::PositionArray& p)
{
    std::vector<glm::vec3> out(p.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = glm::vec3(p[i]);
    return out;
}

std::vector<glm::uvec3> packed_triangles(const abcd::TriangleArray& t)
{
    std::vector<glm::uvec3> out(t.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = t[i];
    return out;
}

// World.collide, collide_object and collide_sets (`run`): the frame with the GIL released,
// the world marked busy meanwhile, a pair filter's or contact callback's
// exception raised after it.
using FrameRun = std::function<abcd::Frame(const abcd::ContactCallback*)>;

PyFrame world_frame(PyWorld& w, const abcd::Options& options, const char* function, py::object callback,
                    const FrameRun& run)
{
    w.require_idle(function);
    if (!callback.is_none() && !PyCallable_Check(callback.ptr()))
        throw py::type_error(argument(function, "callback") + " must be callable or None, got " +
                             py::repr(callback).cast<std::string>());
    // As the pair filter: called where the GIL is released, so it takes it;
    // an exception stops the frame (false) and is raised once it has ended.
    // The Result is only valid during the call, so Python gets a copy.
    std::optional<py::error_already_set> callback_error;
    abcd::ContactCallback on_contact;
    if (!callback.is_none())
        on_contact = [&](abcd::ObjectId a, abcd::ObjectId b, const abcd::Result& result) {
            py::gil_scoped_acquire gil;
            try {
                const py::object verdict = callback(a, b, to_python(abcd::Result(result), options, 0));
                if (verdict.is_none()) return true;  // a callback that returns nothing goes on
                const int truth = PyObject_IsTrue(verdict.ptr());
                if (truth < 0) throw py::error_already_set();
                return truth == 1;
            } catch (py::error_already_set& e) {
                callback_error.emplace(std::move(e));
            }
            return false;
        };
    abcd::Frame frame;
    w.filter_error->reset();
    {
        w.colliding = true;
        struct Idle {
            bool& flag;
            ~Idle() { flag = false; }  // with the GIL held again: the release below ends first
        } idle{w.colliding};
        py::gil_scoped_release release;
        frame = run(on_contact ? &on_contact : nullptr);
    }
    if (w.filter_error->has_value()) {
        py::error_already_set e = std::move(**w.filter_error);
        w.filter_error->reset();
        throw std::move(e);
    }
    if (callback_error) throw std::move(*callback_error);
    PyFrame out{{}, frame.box_pairs, frame.filtered_pairs, frame.stopped, stats_dict(frame.stats, options)};
    for (abcd::ObjectResult& r : frame.collisions)
        out.collisions.push_back({r.a, r.b, to_python(std::move(r.result), options, 0)});
    return out;
}

// World::add owns float32 positions and uint32 indices: other input is
// converted on the way in (add_view reads it as it is).
abcd::Mesh owned_mesh(py::handle vertices, py::handle triangles, const char* function)
{
    const MeshInput in = mesh_arguments(vertices, triangles, function);
    return {float_positions(in.positions.array), packed_triangles(in.triangles.array)};
}

template <typename T>
py::array copy_rows(std::size_t n, const std::function<void(T*, std::size_t)>& fill)
{
    py::array_t<T> out({static_cast<py::ssize_t>(n), py::ssize_t(3)});
    T* data = out.mutable_data();
    for (std::size_t i = 0; i < n; ++i) fill(data + 3 * i, i);
    return out;
}

// A loaded mesh: NumPy arrays over the abcd::Mesh's vectors (writable, so
// that a caller can deform it in place), and what loading changed.
struct PyMesh {
    std::shared_ptr<abcd::Mesh> mesh;
    abcd::LoadReport report;
};

// --- pictures ------------------------------------------------------------------

abcd::PictureOptions picture_options(std::optional<double> azimuth, std::optional<double> elevation, int width,
                                     int height, bool frame_contact)
{
    abcd::PictureOptions o;
    o.azimuth = azimuth;
    o.elevation = elevation;
    o.width = width;
    o.height = height;
    o.frame_contact = frame_contact;
    return o;
}

// An abcd::Image as NumPy's (height, width, 4) uint8, rows top first as the Image's.
NDArray<std::uint8_t> image_array(const abcd::Image& image)
{
    py::array_t<std::uint8_t> out({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)});
    std::memcpy(out.mutable_data(), image.rgba.data(), image.rgba.size());
    return NDArray<std::uint8_t>(out);
}

const abcd::Result& result_of(const PyResult& r) { return *r.owner; }

}  // namespace

PYBIND11_MODULE(_abcd, m)
{
    m.doc() = "A-buffer collision detection of triangle meshes on OpenGL 4.5: the extension under the abcd package";
    m.attr("__version__") = ABCD_VERSION_STRING;

    // abcd.Error is a RuntimeError; abcd.InputError (the caller's input is at
    // fault) is an abcd.Error and a ValueError, so that either except clause
    // catches it. Both carry the library's message, and are named as the
    // package exports them (abcd.Error, not abcd._abcd.Error).
    py::object error = py::reinterpret_steal<py::object>(PyErr_NewException("abcd.Error", PyExc_RuntimeError, nullptr));
    py::object input_error = py::reinterpret_steal<py::object>(
        PyErr_NewException("abcd.InputError", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr(), nullptr));
    m.attr("Error") = error;
    m.attr("InputError") = input_error;
    // The module holds both for the interpreter's life.
    static PyObject* error_type = error.ptr();
    static PyObject* input_error_type = input_error.ptr();
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const abcd::InputError& e) {
            PyErr_SetString(input_error_type, e.what());
        } catch (const abcd::Error& e) {
            PyErr_SetString(error_type, e.what());
        }
    });

    py::class_<abcd::Context>(m, "Context",
                              "A headless OpenGL 4.5 context (EGL), current on the thread that creates it: use "
                              "the Detectors and Worlds made on it from that thread only.")
        .def(py::init([](const std::string& platform, int device, std::optional<bool> debug, int renderer_threads) {
                 abcd::ContextOptions o;
                 if (platform == "auto")
                     o.platform = abcd::Platform::Auto;
                 else if (platform == "device")
                     o.platform = abcd::Platform::Device;
                 else if (platform == "surfaceless")
                     o.platform = abcd::Platform::Surfaceless;
                 else
                     throw abcd::InputError("platform='" + platform +
                                            "' is not one of 'auto', 'device', 'surfaceless'");
                 o.device = device;
                 if (debug) o.debug = *debug;
                 o.renderer_threads = renderer_threads;
                 return abcd::Context::create(o);
             }),
             py::arg("platform") = "auto", py::arg("device") = -1, py::arg("debug") = py::none(),
             py::arg("renderer_threads") = -1)
        .def("make_current", &abcd::Context::make_current)
        .def_property_readonly("renderer", &abcd::Context::renderer)
        .def_property_readonly("version", &abcd::Context::version)
        .def_property_readonly("platform", &abcd::Context::platform)
        .def_property_readonly("renderer_threads", &abcd::Context::renderer_threads)
        .def("__repr__",
             [](const abcd::Context& c) { return "<abcd.Context " + c.platform() + ": " + c.renderer() + ">"; });

    py::class_<abcd::Options> options_class(
        m, "Options",
        "Query options by keyword, with the names and defaults of the C++ abcd::Options (<abcd/options.hpp>).");
    define_options(options_class, "option", "abcd.Options");

    py::class_<PyResult>(m, "Result", "Colliding triangle pairs, their segments (world coordinates) and stats.")
        .def_property_readonly(
            "pairs", [](const PyResult& r) { return NDArray<std::uint32_t>(r.pairs); },
            "(n, 2) uint32: triangle of A, triangle of B; sorted, distinct")
        .def_property_readonly(
            "segments", [](const PyResult& r) { return NDArray<double>(r.segments); },
            "(n, 2, 3) float64: where pair k meets, world coordinates")
        .def_property_readonly(
            "normals", [](const PyResult& r) { return NDArray<double>(r.normals); },
            "(n, 2, 3) float64: the two triangles' unit normals, world coordinates (normals=True; else (0, 2, 3))")
        .def_readonly("stats", &PyResult::stats, "dict: the names of collide --json's stats")
        .def("__len__", [](const PyResult& r) { return r.pairs.shape(0); })
        .def("__repr__",
             [](const PyResult& r) { return "<abcd.Result " + std::to_string(r.pairs.shape(0)) + " pairs>"; });

    py::class_<abcd::VolumeOptions> volume_options_class(
        m, "VolumeOptions",
        "Intersection-volume options by keyword, with the names and defaults of the C++ abcd::VolumeOptions "
        "(<abcd/volume.hpp>).");
    define_options(volume_options_class, "volume option", "abcd.VolumeOptions");

    py::class_<PyWrench>(m, "Wrench",
                         "The net effect of a gradient on a rigid object: force = -(sum of the gradients), torque "
                         "about a point (VolumeOptions.about_a, about_b).")
        .def_property_readonly(
            "force", [](const PyWrench& w) { return NDArray<double>(w.force); }, "(3,) float64")
        .def_property_readonly(
            "torque", [](const PyWrench& w) { return NDArray<double>(w.torque); }, "(3,) float64")
        .def("__repr__", [](const PyWrench& w) {
            return "<abcd.Wrench force=" + py::repr(w.force).cast<std::string>() +
                   " torque=" + py::repr(w.torque).cast<std::string>() + ">";
        });

    py::class_<PyVolumeResult>(m, "VolumeResult",
                               "The intersection volume of two closed meshes: the estimate, a bracket [lower, upper] "
                               "that holds the exact volume, the gradient at every vertex, the wrenches, stats.")
        .def_readonly("volume", &PyVolumeResult::volume, "the estimate (pixel centres, three views)")
        .def_readonly("lower", &PyVolumeResult::lower, "the exact volume is at least this")
        .def_readonly("upper", &PyVolumeResult::upper, "and at most this")
        .def_property_readonly(
            "gradient_a", [](const PyVolumeResult& r) { return NDArray<double>(r.gradient_a); },
            "(n, 3) float64: d volume / d position of each vertex of A, world units (gradient=False: (0, 3))")
        .def_property_readonly(
            "gradient_b", [](const PyVolumeResult& r) { return NDArray<double>(r.gradient_b); },
            "(n, 3) float64: the same for B")
        .def_readonly("wrench_a", &PyVolumeResult::wrench_a, "A's, about VolumeOptions.about_a")
        .def_readonly("wrench_b", &PyVolumeResult::wrench_b, "B's, about VolumeOptions.about_b")
        .def_property_readonly(
            "roi",
            [](const PyVolumeResult& r) -> std::optional<NDArray<double>> {
                if (r.roi.is_none()) return std::nullopt;
                return NDArray<double>(r.roi.cast<py::array>());
            },
            "(2, 3) float64, the boxes' overlap (min, max), which holds A and B's intersection; None where "
            "they do not overlap")
        .def_readonly("stats", &PyVolumeResult::stats, "dict: the names of collide --volume --json's volume stats")
        .def("__repr__", [](const PyVolumeResult& r) {
            char text[128];
            std::snprintf(text, sizeof text, "<abcd.VolumeResult %.6g in [%.6g, %.6g]>", r.volume, r.lower, r.upper);
            return std::string(text);
        });

    // No signature lines in the docstrings: stubgen would read them as overloads.
    const char* collide_doc =
        "Colliding triangle pairs of mesh A posed by pose_a against mesh B posed by pose_b. Vertices: (n, 3) "
        "real numbers; triangles: (m, 3) integer indices; poses: 4x4 arrays (row-major math matrices) or None. "
        "Keyword options override `options` (abcd.Options).";
    py::class_<abcd::Detector>(m, "Detector", "Collision queries on a Context (use it on the Context's thread).")
        .def(py::init<const abcd::Context&>(), py::arg("context"), py::keep_alive<1, 2>())
        .def(
            "collide",
            [](abcd::Detector& d, py::object va, py::object ta, py::object pa, py::object vb, py::object tb,
               py::object pb, std::optional<abcd::Options> base, const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                const MeshInput a =
                    mesh_of(va, ta, argument("collide", "vertices_a"), argument("collide", "triangles_a"));
                const MeshInput b =
                    mesh_of(vb, tb, argument("collide", "vertices_b"), argument("collide", "triangles_b"));
                const abcd::Pose pose_a = pose_of(pa, argument("collide", "pose_a")),
                                 pose_b = pose_of(pb, argument("collide", "pose_b"));
                abcd::Result result;
                {
                    // `a` and `b` keep the arrays referenced; only the C++ side runs meanwhile.
                    py::gil_scoped_release release;
                    result = d.collide(a.arrays(), pose_a, b.arrays(), pose_b, options);
                }
                return to_python(std::move(result), options, a.bytes_copied() + b.bytes_copied());
            },
            py::arg("vertices_a"), py::arg("triangles_a"), py::arg("pose_a"), py::arg("vertices_b"),
            py::arg("triangles_b"), py::arg("pose_b"), py::arg("options") = py::none(), collide_doc)
        .def(
            "collide_self",
            [](abcd::Detector& d, py::object v, py::object t, py::object p, std::optional<abcd::Options> base,
               const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                const MeshInput mesh =
                    mesh_of(v, t, argument("collide_self", "vertices"), argument("collide_self", "triangles"));
                const abcd::Pose pose = pose_of(p, argument("collide_self", "pose"));
                abcd::Result result;
                {
                    py::gil_scoped_release release;
                    result = d.collide_self(mesh.arrays(), pose, options);
                }
                return to_python(std::move(result), options, mesh.bytes_copied());
            },
            py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(), py::arg("options") = py::none(),
            "Intersecting pairs (a < b) of triangles of one mesh that share no vertex index.")
        .def(
            "intersection_volume",
            [](abcd::Detector& d, py::object va, py::object ta, py::object pa, py::object vb, py::object tb,
               py::object pb, std::optional<abcd::VolumeOptions> base, const py::kwargs& kwargs) {
                const abcd::VolumeOptions options = volume_options_of(base, kwargs);
                const char* f = "intersection_volume";
                const MeshInput a = mesh_of(va, ta, argument(f, "vertices_a"), argument(f, "triangles_a"));
                const MeshInput b = mesh_of(vb, tb, argument(f, "vertices_b"), argument(f, "triangles_b"));
                const abcd::Pose pose_a = pose_of(pa, argument(f, "pose_a")),
                                 pose_b = pose_of(pb, argument(f, "pose_b"));
                abcd::VolumeResult result;
                {
                    py::gil_scoped_release release;
                    result = d.intersection_volume(a.arrays(), pose_a, b.arrays(), pose_b, options);
                }
                return volume_to_python(std::move(result), a.bytes_copied() + b.bytes_copied());
            },
            py::arg("vertices_a"), py::arg("triangles_a"), py::arg("pose_a"), py::arg("vertices_b"),
            py::arg("triangles_b"), py::arg("pose_b"), py::arg("options") = py::none(),
            "The intersection volume of closed meshes A and B as posed, its bracket and its gradient at every "
            "vertex; arguments as collide's. Keyword options override `options` (abcd.VolumeOptions).")
        .def_property_readonly("samples", &abcd::Detector::samples);

    py::class_<PyObjectResult>(m, "ObjectResult")
        .def_readonly("a", &PyObjectResult::a)
        .def_readonly("b", &PyObjectResult::b)
        .def_readonly("result", &PyObjectResult::result)
        .def("__repr__", [](const PyObjectResult& r) {
            return "<abcd.ObjectResult " + std::to_string(r.a) + " x " + std::to_string(r.b) + ": " +
                   std::to_string(r.result.pairs.shape(0)) + " pairs>";
        });
    py::class_<PyObjectVolume>(m, "ObjectVolume")
        .def_readonly("a", &PyObjectVolume::a)
        .def_readonly("b", &PyObjectVolume::b)
        .def_readonly("result", &PyObjectVolume::result)
        .def("__repr__", [](const PyObjectVolume& v) {
            return "<abcd.ObjectVolume " + std::to_string(v.a) + " x " + std::to_string(v.b) + ": " +
                   std::to_string(v.result.volume) + ">";
        });
    py::class_<PyFrame>(m, "Frame")
        .def_readonly("collisions", &PyFrame::collisions, "list of ObjectResult, sorted by (a, b)")
        .def_readonly("box_pairs", &PyFrame::box_pairs)
        .def_readonly("filtered_pairs", &PyFrame::filtered_pairs)
        .def_readonly("stopped", &PyFrame::stopped, "a contact callback stopped the frame")
        .def_readonly("stats", &PyFrame::stats)
        .def(
            "find",
            [](const PyFrame& f, abcd::ObjectId a, abcd::ObjectId b) -> std::optional<PyObjectResult> {
                if (a > b) std::swap(a, b);
                for (const PyObjectResult& r : f.collisions)
                    if (r.a == a && r.b == b) return r;
                return std::nullopt;
            },
            py::arg("a"), py::arg("b"), "The ObjectResult of objects a and b (either order), or None");

    py::class_<PyWorld>(m, "World", "Many posed objects collided once a frame; use it on the Context's thread.")
        .def(py::init<const abcd::Context&>(), py::arg("context"), py::keep_alive<1, 2>())
        .def(
            "add",
            [](PyWorld& w, py::object v, py::object t, py::object pose, bool self_collision) {
                w.require_idle("add");
                return w.world.add(owned_mesh(v, t, "add"), pose_of(pose, argument("add", "pose")), self_collision);
            },
            py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(), py::arg("self_collision") = false,
            "Adds an object, its mesh copied in; returns its id.")
        .def(
            "add_view",
            [](PyWorld& w, py::object v, py::object t, py::object pose, bool self_collision) {
                w.require_idle("add_view");
                MeshInput in = in_place(mesh_arguments(v, t, "add_view"), "add_view");
                const abcd::ObjectId id =
                    w.world.add_view(in.arrays(), pose_of(pose, argument("add_view", "pose")), self_collision);
                w.views.insert_or_assign(id, std::move(in));
                return id;
            },
            py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(), py::arg("self_collision") = false,
            "Adds an object read in place from the arrays at every collide() (kept referenced by the world): "
            "writing into them deforms it. Arrays it cannot read in place (a list, int64 indices, a byte-swapped "
            "or reversed array) are refused: add() copies those.")
        .def(
            "set_view",
            [](PyWorld& w, abcd::ObjectId id, py::object v, py::object t) {
                w.require_idle("set_view");
                MeshInput in = in_place(mesh_arguments(v, t, "set_view"), "set_view");
                w.world.set_view(id, in.arrays());
                w.views.insert_or_assign(id, std::move(in));
            },
            py::arg("id"), py::arg("vertices"), py::arg("triangles"))
        .def(
            "remove",
            [](PyWorld& w, abcd::ObjectId id) {
                w.require_idle("remove");
                w.world.remove(id);
                w.views.erase(id);
                w.user_data.erase(id);
            },
            py::arg("id"))
        .def(
            "set_pose",
            [](PyWorld& w, abcd::ObjectId id, py::object pose) {
                w.require_idle("set_pose");
                w.world.set_pose(id, pose_of(pose, argument("set_pose", "pose")));
            },
            py::arg("id"), py::arg("pose"))
        .def(
            "set_positions",
            [](PyWorld& w, abcd::ObjectId id, py::object v) {
                w.require_idle("set_positions");
                w.world.set_positions(id,
                                      float_positions(positions_of(v, argument("set_positions", "vertices")).array));
                w.views.erase(id);  // copied in: the object no longer reads the arrays
            },
            py::arg("id"), py::arg("vertices"))
        .def(
            "set_triangles",
            [](PyWorld& w, abcd::ObjectId id, py::object t) {
                w.require_idle("set_triangles");
                w.world.set_triangles(id,
                                      packed_triangles(triangles_of(t, argument("set_triangles", "triangles")).array));
                w.views.erase(id);  // owned now, positions and all
            },
            py::arg("id"), py::arg("triangles"))
        .def(
            "set_self_collision",
            [](PyWorld& w, abcd::ObjectId id, bool on) {
                w.require_idle("set_self_collision");
                w.world.set_self_collision(id, on);
            },
            py::arg("id"), py::arg("on"))
        .def(
            "set_filter",
            [](PyWorld& w, abcd::ObjectId id, std::uint32_t group, std::uint32_t mask) {
                w.require_idle("set_filter");
                w.world.set_filter(id, {group, mask});
            },
            py::arg("id"), py::arg("group") = 1, py::arg("mask") = UINT32_MAX,
            "Objects i and j meet only where (group_i & mask_j) and (group_j & mask_i) are non-zero.")
        .def(
            "filter",
            [](const PyWorld& w, abcd::ObjectId id) {
                const abcd::CollisionFilter f = w.world.filter(id);
                return py::make_tuple(f.group, f.mask);
            },
            py::arg("id"), "(group, mask)")
        .def(
            "set_pair_filter",
            [](PyWorld& w, py::object filter) {
                w.require_idle("set_pair_filter");
                if (filter.is_none()) {
                    w.world.set_pair_filter({});
                    return;
                }
                if (!PyCallable_Check(filter.ptr())) throw py::type_error("the pair filter must be callable or None");
                // Called inside World::collide, where the GIL is released:
                // it takes the GIL for the call. The callable is held by a
                // shared_ptr, so that copies of the std::function inside the
                // library touch no Python reference count. An exception is
                // kept (the pair skipped) and raised when the frame ends.
                auto held = std::make_shared<py::object>(std::move(filter));
                auto pending = w.filter_error;
                w.world.set_pair_filter([held, pending](abcd::ObjectId a, abcd::ObjectId b) {
                    py::gil_scoped_acquire gil;
                    if (pending->has_value()) return false;
                    try {
                        const py::object verdict = (*held)(a, b);
                        const int truth = PyObject_IsTrue(verdict.ptr());  // any truthy value, as `if` reads it
                        if (truth < 0) throw py::error_already_set();
                        return truth == 1;
                    } catch (py::error_already_set& e) {
                        pending->emplace(std::move(e));
                    }
                    return false;
                });
            },
            py::arg("filter"),
            "filter(a, b) -> bool for each object pair (a < b) whose boxes overlap and whose groups meet; "
            "False skips it. None removes it.")
        .def(
            "set_user_data",
            [](PyWorld& w, abcd::ObjectId id, py::object data) {
                (void)w.world.filter(id);  // throws abcd.Error for an unknown id
                if (data.is_none())
                    w.user_data.erase(id);
                else
                    w.user_data.insert_or_assign(id, std::move(data));
            },
            py::arg("id"), py::arg("data"), "Any Python object, kept for the object and handed back by user_data")
        .def(
            "user_data",
            [](const PyWorld& w, abcd::ObjectId id) -> py::object {
                (void)w.world.filter(id);
                const auto it = w.user_data.find(id);
                return it == w.user_data.end() ? py::none() : it->second;
            },
            py::arg("id"))
        .def(
            "mesh",
            [](const PyWorld& w, abcd::ObjectId id) {
                // Copies: the world's arrays change with the object.
                const abcd::MeshArrays mesh = w.world.mesh(id);
                const abcd::PositionArray p = mesh.positions;
                const abcd::TriangleArray t = mesh.triangles;
                py::array positions = p.type == abcd::CoordinateType::Float32
                                          ? copy_rows<float>(p.size(),
                                                             [&](float* row, std::size_t i) {
                                                                 const glm::vec3 v(p[i]);
                                                                 row[0] = v.x, row[1] = v.y, row[2] = v.z;
                                                             })
                                          : copy_rows<double>(p.size(), [&](double* row, std::size_t i) {
                                                const glm::dvec3 v = p[i];
                                                row[0] = v.x, row[1] = v.y, row[2] = v.z;
                                            });
                py::array triangles = copy_rows<std::uint32_t>(t.size(), [&](std::uint32_t* row, std::size_t i) {
                    const glm::uvec3 v = t[i];
                    row[0] = v.x, row[1] = v.y, row[2] = v.z;
                });
                return py::make_tuple(positions, triangles);
            },
            py::arg("id"), "(vertices, triangles): copies of the object's mesh as the world reads it")
        .def("__len__", [](const PyWorld& w) { return w.world.size(); })
        .def(
            "collide",
            [](PyWorld& w, std::optional<abcd::Options> base, py::object callback, const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                return world_frame(w, options, "collide", std::move(callback), [&](const abcd::ContactCallback* c) {
                    return c ? w.world.collide(options, *c) : w.world.collide(options);
                });
            },
            py::arg("options") = py::none(), py::arg("callback") = py::none(),
            "One frame. callback(a, b, result) is called with each colliding object pair as its narrow phase "
            "ends; False stops the frame (Frame.stopped).")
        .def(
            "collide_object",
            [](PyWorld& w, abcd::ObjectId id, std::optional<abcd::Options> base, py::object callback,
               const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                return world_frame(
                    w, options, "collide_object", std::move(callback), [&](const abcd::ContactCallback* c) {
                        return c ? w.world.collide_object(id, options, *c) : w.world.collide_object(id, options);
                    });
            },
            py::arg("id"), py::arg("options") = py::none(), py::arg("callback") = py::none(),
            "The part of a frame that involves object id (its pairs with every object whose box overlaps its own, and "
            "its self-collision if marked)")
        .def(
            "collide_sets",
            [](PyWorld& w, std::vector<abcd::ObjectId> first, std::vector<abcd::ObjectId> second,
               std::optional<abcd::Options> base, py::object callback, const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                return world_frame(w, options, "collide_sets", std::move(callback),
                                   [&](const abcd::ContactCallback* c) {
                                       return c ? w.world.collide_sets(first, second, options, *c)
                                                : w.world.collide_sets(first, second, options);
                                   });
            },
            py::arg("first"), py::arg("second"), py::arg("options") = py::none(), py::arg("callback") = py::none(),
            "The queries between two sets of object ids: each pair with one object in each set whose boxes overlap "
            "and whose filters meet, once, and the self-collision of a marked object in both")
        .def(
            "intersection_volumes",
            [](PyWorld& w, const PyFrame& frame, std::optional<abcd::VolumeOptions> base, const py::kwargs& kwargs) {
                const abcd::VolumeOptions options = volume_options_of(base, kwargs);
                // Only which objects collide: the volumes are of the objects as posed now.
                abcd::Frame f;
                for (const PyObjectResult& r : frame.collisions) f.collisions.push_back({r.a, r.b, {}});
                std::vector<abcd::ObjectVolume> volumes;
                {
                    py::gil_scoped_release release;
                    volumes = w.world.intersection_volumes(f, options);
                }
                std::vector<PyObjectVolume> out;
                for (abcd::ObjectVolume& v : volumes)
                    out.push_back({v.a, v.b, volume_to_python(std::move(v.result), 0)});
                return out;
            },
            py::arg("frame"), py::arg("options") = py::none(),
            "The intersection volume (as Detector.intersection_volume) of every colliding pair of distinct objects "
            "in `frame`, of the objects as posed now: a list of ObjectVolume (a, b, result), in the frame's order. "
            "Keyword options override `options` (abcd.VolumeOptions)")
        .def(
            "draw",
            [](const PyWorld& w, const PyFrame& frame, std::optional<double> azimuth, std::optional<double> elevation,
               int width, int height, bool frame_contact) {
                abcd::Frame f;
                for (const PyObjectResult& r : frame.collisions) f.collisions.push_back({r.a, r.b, *r.result.owner});
                return image_array(w.world.draw(f, picture_options(azimuth, elevation, width, height, frame_contact)));
            },
            py::arg("frame"), py::arg("azimuth") = py::none(), py::arg("elevation") = py::none(),
            py::arg("width") = 800, py::arg("height") = 600, py::arg("frame_contact") = true,
            "A picture of every object as posed now, the frame's colliding triangles highlighted and its segments "
            "drawn: (height, width, 4) uint8 RGBA, rows top first");

    // vertices and faces: the names trimesh gives the same arrays, so that
    // code written for either reads both.
    const auto positions = [](py::object self) {
        const PyMesh& pm = self.cast<const PyMesh&>();
        return NDArray<float>(py::array_t<float>({static_cast<py::ssize_t>(pm.mesh->positions.size()), py::ssize_t(3)},
                                                 reinterpret_cast<const float*>(pm.mesh->positions.data()), self));
    };
    const auto triangles = [](py::object self) {
        const PyMesh& pm = self.cast<const PyMesh&>();
        return NDArray<std::uint32_t>(
            py::array_t<std::uint32_t>({static_cast<py::ssize_t>(pm.mesh->triangles.size()), py::ssize_t(3)},
                                       reinterpret_cast<const std::uint32_t*>(pm.mesh->triangles.data()), self));
    };
    py::class_<PyMesh>(m, "Mesh", "A mesh loaded by load_mesh: positions (n, 3) float32, triangles (m, 3) uint32.")
        .def_property_readonly("positions", positions)
        .def_property_readonly("triangles", triangles)
        .def_property_readonly("vertices", positions, "positions (trimesh's name)")
        .def_property_readonly("faces", triangles, "triangles (trimesh's name)")
        .def_property_readonly("report",
                               [](const PyMesh& pm) {
                                   py::dict d;
                                   d["meshes"] = pm.report.meshes;
                                   d["polygons_split"] = pm.report.polygons_split;
                                   d["points_and_lines"] = pm.report.points_and_lines;
                                   d["degenerate_triangles"] = pm.report.degenerate_triangles;
                                   return d;
                               })
        .def("__iter__",
             [](py::object self) {
                 // vertices, triangles = abcd.load_mesh(path)
                 return py::iter(py::make_tuple(self.attr("positions"), self.attr("triangles")));
             })
        .def("__repr__", [](const PyMesh& pm) {
            return "<abcd.Mesh " + std::to_string(pm.mesh->positions.size()) + " vertices, " +
                   std::to_string(pm.mesh->triangles.size()) + " triangles>";
        });

    m.def(
        "draw",
        [](const abcd::Context& context, py::object va, py::object ta, py::object pa, py::object vb, py::object tb,
           py::object pb, const PyResult& result, std::optional<double> azimuth, std::optional<double> elevation,
           int width, int height, bool frame_contact) {
            const MeshInput a = mesh_of(va, ta, argument("draw", "vertices_a"), argument("draw", "triangles_a"));
            const MeshInput b = mesh_of(vb, tb, argument("draw", "vertices_b"), argument("draw", "triangles_b"));
            const abcd::Pose pose_a = pose_of(pa, argument("draw", "pose_a")),
                             pose_b = pose_of(pb, argument("draw", "pose_b"));
            return image_array(abcd::draw(context, a.arrays(), pose_a, b.arrays(), pose_b, result_of(result),
                                          picture_options(azimuth, elevation, width, height, frame_contact)));
        },
        py::arg("context"), py::arg("vertices_a"), py::arg("triangles_a"), py::arg("pose_a"), py::arg("vertices_b"),
        py::arg("triangles_b"), py::arg("pose_b"), py::arg("result"), py::arg("azimuth") = py::none(),
        py::arg("elevation") = py::none(), py::arg("width") = 800, py::arg("height") = 600,
        py::arg("frame_contact") = true,
        "A picture of a query: A and B shaded, the result's pairs highlighted, its segments drawn; (height, width, "
        "4) uint8 RGBA, rows top first");
    m.def(
        "draw_self",
        [](const abcd::Context& context, py::object v, py::object t, py::object p, const PyResult& result,
           std::optional<double> azimuth, std::optional<double> elevation, int width, int height, bool frame_contact) {
            const MeshInput mesh = mesh_of(v, t, argument("draw_self", "vertices"), argument("draw_self", "triangles"));
            return image_array(abcd::draw_self(context, mesh.arrays(), pose_of(p, argument("draw_self", "pose")),
                                               result_of(result),
                                               picture_options(azimuth, elevation, width, height, frame_contact)));
        },
        py::arg("context"), py::arg("vertices"), py::arg("triangles"), py::arg("pose"), py::arg("result"),
        py::arg("azimuth") = py::none(), py::arg("elevation") = py::none(), py::arg("width") = 800,
        py::arg("height") = 600, py::arg("frame_contact") = true, "A picture of a self-collision query; as draw");
    m.def(
        "write_png",
        [](py::object image, const std::string& path) {
            const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
            if (!a || a.ndim() != 3 || a.shape(2) != 4)
                throw py::type_error(argument("write_png", "image") +
                                     " must be a (height, width, 4) uint8 array, as draw gives");
            abcd::Image out;
            out.height = static_cast<int>(a.shape(0));
            out.width = static_cast<int>(a.shape(1));
            out.rgba.assign(a.data(), a.data() + a.size());
            abcd::write_png(out, path);
        },
        py::arg("image"), py::arg("path"), "Writes a (height, width, 4) uint8 RGBA image as an 8-bit RGB PNG");
    m.def(
        "load_mesh",
        [](const std::filesystem::path& path) {
            PyMesh out{std::make_shared<abcd::Mesh>(), {}};
            {
                py::gil_scoped_release release;
                *out.mesh = abcd::load_mesh(path, &out.report);
            }
            return out;
        },
        py::arg("path"), "Every triangle of a mesh file assimp reads (OBJ, PLY, STL, OFF, ...), vertices welded.");

    m.def(
        "validate",
        [](py::object v, py::object t, const std::string& name) {
            const MeshInput in = mesh_arguments(v, t, "validate");
            abcd::validate(in.arrays(), name);
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("name") = "mesh",
        "Raises abcd.InputError naming the first offending element of an unusable mesh.");
}
