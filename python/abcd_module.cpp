// The Python module `abcd`: Context, Detector, World, load_mesh and the
// library's errors, over NumPy arrays (docs/python.md).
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
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/options.hpp"
#include "abcd/result.hpp"
#include "abcd/version.hpp"
#include "abcd/world.hpp"

namespace py = pybind11;

namespace {

// --- meshes from NumPy arrays ------------------------------------------------

bool aligned(const void* p, std::size_t alignment) { return reinterpret_cast<std::uintptr_t>(p) % alignment == 0; }

std::string shape_of(const py::array& a)
{
    std::string out = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) out += (d ? ", " : "") + std::to_string(a.shape(d));
    return out + (a.ndim() == 1 ? ",)" : ")");
}

// An (n, 3) array of `what` (vertices or triangles), else abcd.InputError.
py::array rows_of_three(py::handle object, const std::string& name, const char* what)
{
    py::array a = py::array::ensure(object);
    if (!a) throw abcd::InputError(name + " must be an array of " + what + ", shape (n, 3)");
    if (a.ndim() != 2 || a.shape(1) != 3)
        throw abcd::InputError(name + " must have shape (n, 3) (one row of three per " +
                               std::string(what).substr(0, std::strlen(what) - 1) + "), got " + shape_of(a));
    return a;
}

// True where `a` is C-contiguous rows of three `T`, aligned for T.
template <typename T>
bool packed_rows(const py::array& a)
{
    return a.dtype().is(py::dtype::of<T>()) && (a.flags() & py::array::c_style) != 0 &&
           aligned(a.data(), alignof(T));
}

// Vertex positions: float32 C-contiguous rows are read in place; other
// real arrays (float64, integers, strided views) are converted to float32.
struct PositionInput {
    py::array keep;  // the array the span points into, referenced until the query returns
    std::span<const glm::vec3> span;
    std::size_t bytes_copied = 0;
};

PositionInput positions_of(py::handle object, const std::string& name)
{
    py::array a = rows_of_three(object, name, "vertices");
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
        throw abcd::InputError(name + " must hold real numbers, got dtype " + py::str(a.dtype()).cast<std::string>());
    PositionInput in;
    if (!packed_rows<float>(a)) {
        a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
        if (!a) throw abcd::InputError(name + " cannot be converted to float32 rows");
        in.bytes_copied = static_cast<std::size_t>(a.nbytes());
    }
    in.keep = a;
    in.span = {static_cast<const glm::vec3*>(a.data()), static_cast<std::size_t>(a.shape(0))};
    return in;
}

// Triangle indices: uint32 C-contiguous rows are read in place, and so are
// int32 ones whose values are all non-negative (the same bits); others are
// converted after a check that every index fits, so that a negative or huge
// index is refused as itself instead of wrapping to another vertex.
struct TriangleInput {
    py::array keep;
    std::span<const glm::uvec3> span;
    std::size_t bytes_copied = 0;
};

TriangleInput triangles_of(py::handle object, const std::string& name)
{
    py::array a = rows_of_three(object, name, "triangles");
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u')
        throw abcd::InputError(name + " must hold integer vertex indices, got dtype " +
                               py::str(a.dtype()).cast<std::string>());
    TriangleInput in;
    const bool fits_bits = packed_rows<std::uint32_t>(a) || packed_rows<std::int32_t>(a);
    const bool may_wrap = !a.dtype().is(py::dtype::of<std::uint32_t>()) && !a.dtype().is(py::dtype::of<std::uint16_t>()) &&
                          !a.dtype().is(py::dtype::of<std::uint8_t>());
    if (may_wrap && a.size() > 0) {
        // Python integers: exact for every NumPy integer type.
        const py::object lo = a.attr("min")(), hi = a.attr("max")();
        if (lo < py::int_(0))
            throw abcd::InputError(name + " holds the index " + py::repr(lo).cast<std::string>() +
                                   ": vertex indices are 0 or more");
        if (hi > py::int_(UINT32_MAX))
            throw abcd::InputError(name + " holds the index " + py::repr(hi).cast<std::string>() +
                                   ": vertex indices are 32-bit");
    }
    if (!fits_bits) {
        a = py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>::ensure(a);
        if (!a) throw abcd::InputError(name + " cannot be converted to uint32 rows");
        in.bytes_copied = static_cast<std::size_t>(a.nbytes());
    }
    in.keep = a;
    in.span = {static_cast<const glm::uvec3*>(a.data()), static_cast<std::size_t>(a.shape(0))};
    return in;
}

struct MeshInput {
    PositionInput positions;
    TriangleInput triangles;
    abcd::MeshView view() const { return {positions.span, triangles.span}; }
    std::size_t bytes_copied() const { return positions.bytes_copied + triangles.bytes_copied; }
};

MeshInput mesh_of(py::handle vertices, py::handle triangles, const std::string& v, const std::string& t)
{
    return {positions_of(vertices, v), triangles_of(triangles, t)};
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

const char* mode_name(abcd::Mode m) { return m == abcd::Mode::Conservative ? "conservative" : "fast"; }
const char* abuffer_name(abcd::ABufferKind k) { return k == abcd::ABufferKind::Lists ? "lists" : "stencil"; }
const char* reduction_name(abcd::Reduction r) { return r == abcd::Reduction::Compute ? "compute" : "feedback"; }
const char* axis_name(abcd::Axis a)
{
    static const char* names[] = {"auto", "x", "y", "z", "skew"};  // in the order of abcd::Axis
    return names[static_cast<int>(a)];
}

// The value among `names` (in enum order), else abcd.InputError listing them.
template <typename E, std::size_t N>
E enum_of(py::handle value, const char* option, const char* const (&names)[N])
{
    const std::string text = py::str(value);
    for (std::size_t i = 0; i < N; ++i)
        if (text == names[i]) return static_cast<E>(i);
    std::string list;
    for (std::size_t i = 0; i < N; ++i) list += (i ? ", '" : "'") + std::string(names[i]) + "'";
    throw abcd::InputError("option " + std::string(option) + "='" + text + "' is not one of " + list);
}

std::optional<double> optional_of(py::handle value)
{
    return value.is_none() ? std::nullopt : std::optional<double>(value.cast<double>());
}
py::object optional_out(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::object(py::none()); }

// Every option by its C++ (and collide --json) name: how to set it from a
// Python value and how to read it back.
struct OptionField {
    std::function<void(abcd::Options&, py::handle)> set;
    std::function<py::object(const abcd::Options&)> get;
};

const std::map<std::string, OptionField>& option_fields()
{
    static const char* const modes[] = {"fast", "conservative"};  // abcd::Mode order
    static const char* const axes[] = {"auto", "x", "y", "z", "skew"};
    static const char* const abuffers[] = {"stencil", "lists"};
    static const char* const reductions[] = {"feedback", "compute"};
#define ABCD_NUMBER(field, type)                                                                                   \
    {#field, {[](abcd::Options& o, py::handle v) { o.field = v.cast<type>(); },                                    \
              [](const abcd::Options& o) -> py::object { return py::cast(o.field); }}}
    static const std::map<std::string, OptionField> fields = {
        {"mode", {[](abcd::Options& o, py::handle v) { o.mode = enum_of<abcd::Mode>(v, "mode", modes); },
                  [](const abcd::Options& o) -> py::object { return py::str(mode_name(o.mode)); }}},
        {"axis", {[](abcd::Options& o, py::handle v) { o.axis = enum_of<abcd::Axis>(v, "axis", axes); },
                  [](const abcd::Options& o) -> py::object { return py::str(axis_name(o.axis)); }}},
        {"abuffer",
         {[](abcd::Options& o, py::handle v) { o.abuffer = enum_of<abcd::ABufferKind>(v, "abuffer", abuffers); },
          [](const abcd::Options& o) -> py::object { return py::str(abuffer_name(o.abuffer)); }}},
        {"reduction",
         {[](abcd::Options& o, py::handle v) { o.reduction = enum_of<abcd::Reduction>(v, "reduction", reductions); },
          [](const abcd::Options& o) -> py::object { return py::str(reduction_name(o.reduction)); }}},
        {"pixel_size", {[](abcd::Options& o, py::handle v) { o.pixel_size = optional_of(v); },
                        [](const abcd::Options& o) { return optional_out(o.pixel_size); }}},
        {"eps", {[](abcd::Options& o, py::handle v) { o.eps = optional_of(v); },
                 [](const abcd::Options& o) { return optional_out(o.eps); }}},
        ABCD_NUMBER(resolution, int),
        ABCD_NUMBER(abuffer_side, int),
        ABCD_NUMBER(edge_pixels, double),
        ABCD_NUMBER(pixel_budget, int),
        ABCD_NUMBER(slope_aware, bool),
        ABCD_NUMBER(max_passes, int),
        ABCD_NUMBER(max_memory_mib, int),
        ABCD_NUMBER(max_queries, int),
        ABCD_NUMBER(views, int),
    };
#undef ABCD_NUMBER
    return fields;
}

std::string option_names()
{
    std::string out;
    for (const auto& [name, field] : option_fields()) out += (out.empty() ? "" : ", ") + name;
    return out;
}

void set_option(abcd::Options& options, const std::string& name, py::handle value)
{
    const auto& fields = option_fields();
    const auto it = fields.find(name);
    if (it == fields.end())
        throw py::type_error("unknown option '" + name + "' (the options: " + option_names() + ")");
    try {
        it->second.set(options, value);
    } catch (const py::cast_error&) {
        throw py::type_error("option " + name + " cannot be " + py::repr(value).cast<std::string>());
    }
}

// Options from keyword arguments, over a base (an abcd.Options or defaults);
// validated here so that a bad value is refused before any work.
abcd::Options options_of(const std::optional<abcd::Options>& base, const py::kwargs& kwargs)
{
    abcd::Options options = base.value_or(abcd::Options{});
    for (const auto& [key, value] : kwargs) set_option(options, key.cast<std::string>(), value);
    options.validate();
    return options;
}

// --- results -----------------------------------------------------------------

// The names and order of collide --json's "stats" (apps/collide/report.cpp).
py::dict stats_dict(const abcd::Stats& s, const abcd::Options& o)
{
    py::dict d;
    d["abuffer"] = abuffer_name(o.abuffer);
    d["reduction"] = reduction_name(o.reduction);
    d["views"] = s.views;
    d["abuffers"] = s.abuffers;
    d["resolution"] = s.resolution;
    d["width"] = s.width;
    d["height"] = s.height;
    d["axis"] = s.axis;
    d["samples"] = s.samples;
    d["passes"] = s.passes;
    d["triangles_rendered"] = s.triangles_rendered;
    d["fragments"] = s.fragments;
    d["fragments_captured"] = s.fragments_captured;
    d["max_depth_complexity"] = s.max_depth_complexity;
    d["overflowed_pixels"] = s.overflowed_pixels;
    d["cells_skipped"] = s.cells_skipped;
    d["pcs_dropped"] = s.pcs_dropped;
    d["queries_skipped"] = s.queries_skipped;
    d["complete"] = s.complete();
    d["pcs"] = s.pcs;
    d["pcs_unique"] = s.pcs_unique;
    d["collisions"] = s.collisions;
    d["feedback_regrows"] = s.feedback_regrows;
    d["eps"] = s.eps;
    d["pixel_size"] = s.pixel_size;
    d["broadphase_ms"] = s.broadphase_ms;
    d["gpu_surface_ms"] = s.gpu_surface_ms;
    d["gpu_pcs_ms"] = s.gpu_pcs_ms;
    d["gpu_wall_ms"] = s.gpu_wall_ms;
    d["narrowphase_ms"] = s.narrowphase_ms;
    d["total_ms"] = s.total_ms;
    return d;
}

// What Python sees of an abcd::Result: arrays over its vectors, which the
// arrays' base (a capsule owning the Result) keeps alive.
struct PyResult {
    py::array pairs;     // (n, 2) uint32
    py::array segments;  // (n, 2, 3) float64
    py::dict stats;
};

template <typename T>
py::array view_of(const std::shared_ptr<abcd::Result>& owner, const T* data, std::vector<py::ssize_t> shape,
                   std::vector<py::ssize_t> strides, const py::dtype& dtype)
{
    if (shape[0] == 0) return py::array(dtype, shape);  // no data to point at
    // The capsule holds a reference to the shared Result for the array's life.
    auto* hold = new std::shared_ptr<abcd::Result>(owner);
    py::capsule base(hold, [](void* p) { delete static_cast<std::shared_ptr<abcd::Result>*>(p); });
    return py::array(dtype, shape, strides, data, base);
}

PyResult to_python(abcd::Result&& result, const abcd::Options& options, std::size_t bytes_copied)
{
    auto owner = std::make_shared<abcd::Result>(std::move(result));
    const auto n = static_cast<py::ssize_t>(owner->pairs.size());
    static_assert(sizeof(abcd::TrianglePair) == 2 * sizeof(std::uint32_t));
    static_assert(sizeof(abcd::Segment) == 6 * sizeof(double));
    PyResult out;
    out.pairs = view_of(owner, owner->pairs.data(), {n, 2}, {sizeof(abcd::TrianglePair), sizeof(std::uint32_t)},
                        py::dtype::of<std::uint32_t>());
    out.segments = view_of(owner, owner->segments.data(), {n, 2, 3},
                           {sizeof(abcd::Segment), sizeof(glm::dvec3), sizeof(double)}, py::dtype::of<double>());
    out.stats = stats_dict(owner->stats, options);
    out.stats["python_bytes_copied"] = bytes_copied;
    return out;
}

// --- World ------------------------------------------------------------------

struct PyObjectResult {
    abcd::ObjectId a, b;
    PyResult result;
};

struct PyFrame {
    std::vector<PyObjectResult> collisions;
    std::size_t box_pairs;
    double broadphase_ms, total_ms;
    py::dict stats;
};

abcd::Mesh owned_mesh(py::handle vertices, py::handle triangles)
{
    const MeshInput in = mesh_of(vertices, triangles, "vertices", "triangles");
    return {{in.positions.span.begin(), in.positions.span.end()}, {in.triangles.span.begin(), in.triangles.span.end()}};
}

// A loaded mesh: NumPy arrays over the abcd::Mesh's vectors (writable, so
// that a caller can deform it in place), and what loading changed.
struct PyMesh {
    std::shared_ptr<abcd::Mesh> mesh;
    abcd::LoadReport report;
};

} // namespace

PYBIND11_MODULE(abcd, m)
{
    m.doc() = "A-buffer collision detection of triangle meshes on OpenGL 4.5 (docs/python.md)";
    m.attr("__version__") = ABCD_VERSION_STRING;

    // abcd.Error is a RuntimeError; abcd.InputError (the caller's input is at
    // fault) is an abcd.Error and a ValueError, so that either except clause
    // catches it. Both carry the library's message.
    static py::exception<abcd::Error> error(m, "Error", PyExc_RuntimeError);
    py::object input_error = py::reinterpret_steal<py::object>(
        PyErr_NewException("abcd.InputError", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr(), nullptr));
    m.attr("InputError") = input_error;
    static PyObject* input_error_type = input_error.ptr();
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const abcd::InputError& e) {
            PyErr_SetString(input_error_type, e.what());
        } catch (const abcd::Error& e) {
            PyErr_SetString(error.ptr(), e.what());
        }
    });

    py::class_<abcd::Context>(m, "Context",
                              "A headless OpenGL 4.5 context (EGL), current on the thread that creates it: use "
                              "the Detectors and Worlds made on it from that thread only.")
        .def(py::init([](const std::string& platform, int device, std::optional<bool> debug) {
                 abcd::ContextOptions o;
                 if (platform == "auto") o.platform = abcd::Platform::Auto;
                 else if (platform == "device") o.platform = abcd::Platform::Device;
                 else if (platform == "surfaceless") o.platform = abcd::Platform::Surfaceless;
                 else
                     throw abcd::InputError("platform='" + platform +
                                            "' is not one of 'auto', 'device', 'surfaceless'");
                 o.device = device;
                 if (debug) o.debug = *debug;
                 return abcd::Context::create(o);
             }),
             py::arg("platform") = "auto", py::arg("device") = -1, py::arg("debug") = py::none())
        .def("make_current", &abcd::Context::make_current)
        .def_property_readonly("renderer", &abcd::Context::renderer)
        .def_property_readonly("version", &abcd::Context::version)
        .def_property_readonly("platform", &abcd::Context::platform)
        .def("__repr__", [](const abcd::Context& c) { return "<abcd.Context " + c.platform() + ": " + c.renderer() + ">"; });

    py::class_<abcd::Options>(m, "Options",
                              "Query options by keyword, with the C++ names and defaults (lib/include/abcd/options.hpp).")
        .def(py::init([](const py::kwargs& kwargs) { return options_of(std::nullopt, kwargs); }))
        .def("__getattr__",
             [](const abcd::Options& o, const std::string& name) {
                 const auto& fields = option_fields();
                 const auto it = fields.find(name);
                 if (it == fields.end()) throw py::attribute_error("abcd.Options has no option '" + name + "'");
                 return it->second.get(o);
             })
        .def("__setattr__",
             [](abcd::Options& o, const std::string& name, py::handle value) {
                 abcd::Options changed = o;
                 set_option(changed, name, value);
                 changed.validate();
                 o = changed;
             })
        .def("as_dict",
             [](const abcd::Options& o) {
                 py::dict d;
                 for (const auto& [name, field] : option_fields()) d[py::str(name)] = field.get(o);
                 return d;
             })
        .def("__repr__", [](const abcd::Options& o) {
            std::string out = "abcd.Options(";
            bool first = true;
            for (const auto& [name, field] : option_fields()) {
                out += (first ? "" : ", ") + name + "=" + py::repr(field.get(o)).cast<std::string>();
                first = false;
            }
            return out + ")";
        });

    py::class_<PyResult>(m, "Result", "Colliding triangle pairs, their segments (world coordinates) and stats.")
        .def_readonly("pairs", &PyResult::pairs, "(n, 2) uint32: triangle of A, triangle of B; sorted, distinct")
        .def_readonly("segments", &PyResult::segments, "(n, 2, 3) float64: where pair k meets, world coordinates")
        .def_readonly("stats", &PyResult::stats, "dict: the names of collide --json's stats")
        .def("__len__", [](const PyResult& r) { return r.pairs.shape(0); })
        .def("__repr__", [](const PyResult& r) {
            return "<abcd.Result " + std::to_string(r.pairs.shape(0)) + " pairs>";
        });

    const char* collide_doc =
        "collide(vertices_a, triangles_a, pose_a, vertices_b, triangles_b, pose_b, options=None, **options)\n"
        "Colliding triangle pairs of mesh A posed by pose_a against mesh B posed by pose_b. Vertices: (n, 3) "
        "real numbers; triangles: (m, 3) integer indices; poses: 4x4 arrays (row-major math matrices) or None. "
        "Keyword options override `options` (abcd.Options).";
    py::class_<abcd::Detector>(m, "Detector", "Collision queries on a Context (use it on the Context's thread).")
        .def(py::init<const abcd::Context&>(), py::arg("context"), py::keep_alive<1, 2>())
        .def(
            "collide",
            [](abcd::Detector& d, py::handle va, py::handle ta, py::handle pa, py::handle vb, py::handle tb,
               py::handle pb, std::optional<abcd::Options> base, const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                const MeshInput a = mesh_of(va, ta, "vertices_a", "triangles_a");
                const MeshInput b = mesh_of(vb, tb, "vertices_b", "triangles_b");
                const abcd::Pose pose_a = pose_of(pa, "pose_a"), pose_b = pose_of(pb, "pose_b");
                abcd::Result result;
                {
                    // `a` and `b` keep the arrays referenced; only the C++ side runs meanwhile.
                    py::gil_scoped_release release;
                    result = d.collide(a.view(), pose_a, b.view(), pose_b, options);
                }
                return to_python(std::move(result), options, a.bytes_copied() + b.bytes_copied());
            },
            py::arg("vertices_a"), py::arg("triangles_a"), py::arg("pose_a"), py::arg("vertices_b"),
            py::arg("triangles_b"), py::arg("pose_b"), py::arg("options") = py::none(), collide_doc)
        .def(
            "collide_self",
            [](abcd::Detector& d, py::handle v, py::handle t, py::handle p, std::optional<abcd::Options> base,
               const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                const MeshInput mesh = mesh_of(v, t, "vertices", "triangles");
                const abcd::Pose pose = pose_of(p, "pose");
                abcd::Result result;
                {
                    py::gil_scoped_release release;
                    result = d.collide_self(mesh.view(), pose, options);
                }
                return to_python(std::move(result), options, mesh.bytes_copied());
            },
            py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(), py::arg("options") = py::none(),
            "collide_self(vertices, triangles, pose=None, options=None, **options)\n"
            "Intersecting pairs (a < b) of triangles of one mesh that share no vertex index.")
        .def_property_readonly("samples", &abcd::Detector::samples);

    py::class_<PyObjectResult>(m, "ObjectResult")
        .def_readonly("a", &PyObjectResult::a)
        .def_readonly("b", &PyObjectResult::b)
        .def_readonly("result", &PyObjectResult::result)
        .def("__repr__", [](const PyObjectResult& r) {
            return "<abcd.ObjectResult " + std::to_string(r.a) + " x " + std::to_string(r.b) + ": " +
                   std::to_string(r.result.pairs.shape(0)) + " pairs>";
        });
    py::class_<PyFrame>(m, "Frame")
        .def_readonly("collisions", &PyFrame::collisions, "list of ObjectResult, sorted by (a, b)")
        .def_readonly("box_pairs", &PyFrame::box_pairs)
        .def_readonly("broadphase_ms", &PyFrame::broadphase_ms)
        .def_readonly("total_ms", &PyFrame::total_ms)
        .def_readonly("stats", &PyFrame::stats);

    py::class_<abcd::World>(m, "World",
                            "Many posed objects collided once a frame (meshes copied in; use it on the Context's "
                            "thread).")
        .def(py::init<const abcd::Context&>(), py::arg("context"), py::keep_alive<1, 2>())
        .def(
            "add",
            [](abcd::World& w, py::handle v, py::handle t, py::handle pose, bool self_collision) {
                return w.add(owned_mesh(v, t), pose_of(pose, "pose"), self_collision);
            },
            py::arg("vertices"), py::arg("triangles"), py::arg("pose") = py::none(),
            py::arg("self_collision") = false)
        .def("remove", &abcd::World::remove, py::arg("id"))
        .def(
            "set_pose", [](abcd::World& w, abcd::ObjectId id, py::handle pose) { w.set_pose(id, pose_of(pose, "pose")); },
            py::arg("id"), py::arg("pose"))
        .def(
            "set_positions",
            [](abcd::World& w, abcd::ObjectId id, py::handle v) { w.set_positions(id, positions_of(v, "vertices").span); },
            py::arg("id"), py::arg("vertices"))
        .def(
            "set_triangles",
            [](abcd::World& w, abcd::ObjectId id, py::handle t) {
                w.set_triangles(id, triangles_of(t, "triangles").span);
            },
            py::arg("id"), py::arg("triangles"))
        .def("set_self_collision", &abcd::World::set_self_collision, py::arg("id"), py::arg("on"))
        .def(
            "mesh",
            [](const abcd::World& w, abcd::ObjectId id) {
                // Copies: the world's arrays change with the object.
                const abcd::MeshView view = w.mesh(id);
                py::array_t<float> positions({static_cast<py::ssize_t>(view.positions.size()), py::ssize_t(3)});
                py::array_t<std::uint32_t> triangles({static_cast<py::ssize_t>(view.triangles.size()), py::ssize_t(3)});
                std::memcpy(positions.mutable_data(), view.positions.data(), view.positions.size_bytes());
                std::memcpy(triangles.mutable_data(), view.triangles.data(), view.triangles.size_bytes());
                return py::make_tuple(positions, triangles);
            },
            py::arg("id"), "(vertices, triangles): copies of the object's mesh")
        .def("__len__", &abcd::World::size)
        .def(
            "collide",
            [](abcd::World& w, std::optional<abcd::Options> base, const py::kwargs& kwargs) {
                const abcd::Options options = options_of(base, kwargs);
                abcd::Frame frame;
                {
                    py::gil_scoped_release release;
                    frame = w.collide(options);
                }
                PyFrame out{{}, frame.box_pairs, frame.broadphase_ms, frame.total_ms, stats_dict(frame.stats, options)};
                for (abcd::ObjectResult& r : frame.collisions)
                    out.collisions.push_back({r.a, r.b, to_python(std::move(r.result), options, 0)});
                return out;
            },
            py::arg("options") = py::none(), "collide(options=None, **options) -> Frame");

    py::class_<PyMesh>(m, "Mesh", "A mesh loaded by load_mesh: positions (n, 3) float32, triangles (m, 3) uint32.")
        .def_property_readonly("positions",
                               [](py::object self) {
                                   const PyMesh& pm = self.cast<const PyMesh&>();
                                   return py::array_t<float>({static_cast<py::ssize_t>(pm.mesh->positions.size()),
                                                              py::ssize_t(3)},
                                                             reinterpret_cast<const float*>(pm.mesh->positions.data()),
                                                             self);
                               })
        .def_property_readonly("triangles",
                               [](py::object self) {
                                   const PyMesh& pm = self.cast<const PyMesh&>();
                                   return py::array_t<std::uint32_t>(
                                       {static_cast<py::ssize_t>(pm.mesh->triangles.size()), py::ssize_t(3)},
                                       reinterpret_cast<const std::uint32_t*>(pm.mesh->triangles.data()), self);
                               })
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
        "load_mesh",
        [](const std::filesystem::path& path) {
            PyMesh out{std::make_shared<abcd::Mesh>(), {}};
            {
                py::gil_scoped_release release;
                *out.mesh = abcd::load_mesh(path, &out.report);
            }
            return out;
        },
        py::arg("path"),
        "Every triangle of a mesh file assimp reads (OBJ, PLY, STL, OFF, ...), vertices welded (docs/meshes.md).");

    m.def(
        "validate",
        [](py::handle v, py::handle t, const std::string& name) {
            const MeshInput in = mesh_of(v, t, "vertices", "triangles");
            abcd::validate(in.view(), name);
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("name") = "mesh",
        "Raises abcd.InputError naming the first offending element of an unusable mesh.");
}
