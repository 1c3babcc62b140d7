// abcd-push-apart: a response from the intersection volume's gradient
// (docs/volume.md, "Pushing objects apart"). Two interpenetrating closed
// meshes; frame by frame B moves down the gradient of vol(A ∩ B), rigidly
// (its net force and torque) or vertex by vertex (--deformable), A too
// with --both, until the bracket's upper bound is zero: no overlap left,
// guaranteed. Prints frame,volume,lower,upper,ms as CSV on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/picture.hpp"
#include "abcd/shapes.hpp"
#include "data_dir.hpp"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Settings {
    std::string a, b;  // mesh files; empty: the bundled bunny
    bool spheres = false, deformable = false, both = false;
    std::vector<double> offset;  // B's move into A, world units; empty: the default of the meshes
    double turn = 20.0;          // degrees, about B's centre
    double step = 0.01;          // of B's bounding box diagonal, per frame
    int frames = 300, resolution = 128;
    std::string pictures;
};

struct Body {
    abcd::Mesh mesh;
    abcd::Pose pose{1.0};
};

struct Box {
    glm::dvec3 min{1e300}, max{-1e300};
    glm::dvec3 centre() const { return 0.5 * (min + max); }
    double diagonal() const { return glm::length(max - min); }
};

Box box_of(const Body& body)
{
    Box box;
    for (const glm::vec3& p : body.mesh.positions) {
        const glm::dvec3 w(body.pose * glm::dvec4(glm::dvec3(p), 1.0));
        box.min = glm::min(box.min, w);
        box.max = glm::max(box.max, w);
    }
    return box;
}

// Steepest descent of the volume over a rigid pose: the wrench is minus
// the volume's derivative along translation (force) and rotation (torque,
// about the pose's origin). Turning by an angle t moves points at the
// body's radius by about t * radius, so the torque is taken per radius:
// the step then moves no surface point much further than `length`.
abcd::Pose descend(const abcd::Pose& pose, const abcd::Wrench& w, double length, double radius)
{
    const glm::dvec3 turn = w.torque / radius;
    const double norm = std::sqrt(glm::dot(w.force, w.force) + glm::dot(turn, turn));
    const glm::dvec3 move = length * w.force / norm;
    const glm::dvec3 angle = length * turn / (norm * radius);  // radians, about its axis
    const glm::dvec3 about(pose[3]);
    abcd::Pose next = abcd::translation(move) * pose;
    if (glm::length(angle) > 0.0)
        next = abcd::translation(about + move) * abcd::rotation(glm::length(angle) * 180.0 / std::numbers::pi, angle) *
               abcd::translation(-(about + move)) * next;
    return next;
}

// The largest vertex gradient, which --deformable's rate is set from.
double largest(const std::vector<glm::dvec3>& gradient)
{
    double m = 0.0;
    for (const glm::dvec3& g : gradient) m = std::max(m, glm::length(g));
    return m;
}

bool moving(const std::vector<glm::dvec3>& gradient) { return largest(gradient) > 0.0; }

// --deformable's step (the pose is the identity there): each vertex by
// -rate * its gradient, the rate set on the first frame so that the vertex
// of largest gradient moves `length`: a fixed rate, so that a vertex slows
// as its share of the overlap's surface shrinks. Where no vertex has a
// gradient, the whole mesh moves `length` along the last force.
void deform(abcd::Mesh& mesh, const std::vector<glm::dvec3>& gradient, const abcd::Wrench& last, double length,
            double& rate)
{
    if (!moving(gradient)) {
        const glm::dvec3 move = length * last.force / glm::length(last.force);
        for (glm::vec3& p : mesh.positions) p = glm::vec3(glm::dvec3(p) + move);
        return;
    }
    if (rate == 0.0) rate = length / largest(gradient);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        mesh.positions[i] = glm::vec3(glm::dvec3(mesh.positions[i]) - rate * gradient[i]);
}

// The triangles with a vertex where the gradient is not zero: the part of
// the surface that bounds A ∩ B, highlighted in the pictures.
std::vector<bool> touched(const abcd::Mesh& mesh, const std::vector<glm::dvec3>& gradient)
{
    std::vector<bool> hit(mesh.triangles.size(), false);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) hit[t] = hit[t] || glm::length(gradient[mesh.triangles[t][k]]) > 0.0;
    return hit;
}

std::optional<int> parse(int argc, char** argv, Settings& s)
{
    CLI::App app{"abcd-push-apart: pushes two interpenetrating closed meshes apart along the gradient of their "
                 "intersection volume until its upper bound is zero"};
    app.add_option("a", s.a, "closed mesh A (default: the bundled bunny)");
    app.add_option("b", s.b, "closed mesh B, moved by --offset and --turn into A (default: A's mesh)");
    app.add_flag("--spheres", s.spheres, "two UV spheres of radius 0.5 (720 triangles), B 0.5 along x: a small case");
    app.add_option("--offset", s.offset, "X,Y,Z: B's move into A, world units (default: a quarter of A's size)")
        ->expected(3)
        ->delimiter(',');
    app.add_option("--turn", s.turn, "degrees B is turned about its centre before it moves (default: 20)");
    app.add_option("--step", s.step, "the most a surface point moves a frame, of B's box diagonal (default: 0.01)")
        ->check(CLI::PositiveNumber);
    app.add_option("--frames", s.frames, "the frame cap (default: 300)")->check(CLI::PositiveNumber);
    app.add_option("--resolution", s.resolution, "VolumeOptions::resolution (default: 128)")
        ->check(CLI::Range(8, 4096));
    app.add_flag("--both", s.both, "move A too, along its own gradient (half the step each)");
    app.add_flag("--deformable", s.deformable,
                 "move the vertices along minus their own gradient instead of the whole mesh along its wrench");
    app.add_option("--pictures", s.pictures, "write DIR/frame_00000.png, ... one a frame (DIR is created)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "abcd-push-apart: %s\n", e.what());
        return 2;
    }
    return std::nullopt;
}

// A and B as the command line places them: B turned about its centre, then
// moved by --offset; in --deformable both poses are baked into the
// vertices, since the gradient moves them one by one.
std::pair<Body, Body> bodies(const Settings& s)
{
    Body a, b;
    if (s.spheres) {
        a.mesh = abcd::uv_sphere({});
        b.mesh = a.mesh;
    } else {
        a.mesh = abcd::load_mesh(s.a.empty() ? bench::data_dir() / "bunny.obj" : fs::path(s.a));
        b.mesh = s.b.empty() ? a.mesh : abcd::load_mesh(s.b);
    }
    const Box box = box_of(a);
    const glm::dvec3 size = box.max - box.min;
    const glm::dvec3 offset = !s.offset.empty() ? glm::dvec3(s.offset[0], s.offset[1], s.offset[2])
                              : s.spheres       ? glm::dvec3(0.5, 0.05, 0.02)
                                                : glm::dvec3(0.25 * size.x, 0.05 * size.y, 0.05 * size.z);
    const glm::dvec3 centre = box_of(b).centre();
    b.pose = abcd::translation(centre + offset) * abcd::rotation(s.turn, {0.2, 1.0, 0.1}) * abcd::translation(-centre);
    if (s.deformable)
        for (Body* body : {&a, &b}) {
            for (glm::vec3& p : body->mesh.positions) p = glm::vec3(body->pose * glm::dvec4(glm::dvec3(p), 1.0));
            body->pose = abcd::Pose(1.0);
        }
    return {a, b};
}

void picture(const abcd::Context& context, const Body& a, const Body& b, const abcd::VolumeResult& r,
             const fs::path& file)
{
    std::vector<abcd::PictureObject> objects(2);
    objects[0] = {a.mesh, a.pose, touched(a.mesh, r.gradient_a), abcd::palette::kBaseA, abcd::palette::kHighlightA, {}};
    objects[1] = {b.mesh, b.pose, touched(b.mesh, r.gradient_b), abcd::palette::kBaseB, abcd::palette::kHighlightB, {}};
    abcd::PictureOptions options;
    options.azimuth = 30.0;
    options.elevation = 25.0;
    options.frame_contact = false;  // the same framing every frame
    abcd::write_png(abcd::draw(context, objects, {}, options), file.string());
}

}  // namespace

int main(int argc, char** argv)
{
    Settings s;
    if (const std::optional<int> status = parse(argc, argv, s)) return *status;
    try {
        auto [a, b] = bodies(s);
        if (!s.pictures.empty()) fs::create_directories(s.pictures);
        abcd::Context context = abcd::Context::create();
        abcd::Detector detector(context);
        abcd::VolumeOptions options;
        options.resolution = s.resolution;
        const double length = s.step * box_of(b).diagonal() * (s.both ? 0.5 : 1.0);
        // Where the estimate sees no overlap but the bracket may (the last
        // frames before upper reaches 0), the gradient is zero: the last
        // wrench is kept, and --deformable moves each mesh as a whole along
        // its force (no vertex knows where the rest of the overlap is).
        abcd::Wrench last_a, last_b;
        double rate_a = 0.0, rate_b = 0.0;  // --deformable: length per unit of gradient, from the first frame
        std::optional<abcd::VolumeResult> previous;
        bool rose = false;
        std::printf("frame,volume,lower,upper,ms\n");
        for (int frame = 0;; ++frame) {
            const auto start = Clock::now();
            const abcd::VolumeResult r = detector.intersection_volume(a.mesh, a.pose, b.mesh, b.pose, options);
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
            std::printf("%d,%.9g,%.9g,%.9g,%.2f\n", frame, r.volume, r.lower, r.upper, ms);
            if (!s.pictures.empty()) {
                char name[32];
                std::snprintf(name, sizeof name, "frame_%05d.png", frame);
                picture(context, a, b, r, fs::path(s.pictures) / name);
            }
            // The promise checked: between frames the estimate may rise by
            // its discretisation, which the bracket bounds, and no more.
            if (previous && r.volume > previous->volume + (previous->upper - previous->lower)) {
                std::fprintf(stderr,
                             "abcd-push-apart: frame %d: the volume rose from %g to %g, more than the %g "
                             "the previous bracket allows\n",
                             frame, previous->volume, r.volume, previous->upper - previous->lower);
                rose = true;
            }
            if (r.upper == 0.0) {
                std::fprintf(stderr, "abcd-push-apart: apart after %d frames\n", frame);
                return rose ? 1 : 0;
            }
            if (frame + 1 >= s.frames) {
                std::fprintf(stderr, "abcd-push-apart: still overlapping after %d frames (upper %g)\n", s.frames,
                             r.upper);
                return 1;
            }
            if (moving(r.gradient_b)) last_b = r.wrench_b;
            if (moving(r.gradient_a)) last_a = r.wrench_a;
            if (glm::length(last_b.force) == 0.0 && glm::length(last_b.torque) == 0.0)
                throw abcd::Error("the first frame's gradient is zero: no direction to move in");
            if (s.deformable) {
                deform(b.mesh, r.gradient_b, last_b, length, rate_b);
                if (s.both) deform(a.mesh, r.gradient_a, last_a, length, rate_a);
            } else {
                b.pose = descend(b.pose, last_b, length, 0.5 * box_of(b).diagonal());
                if (s.both && glm::length(last_a.force) + glm::length(last_a.torque) > 0.0)
                    a.pose = descend(a.pose, last_a, length, 0.5 * box_of(a).diagonal());
            }
            previous = r;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "abcd-push-apart: %s\n", e.what());
        return 2;
    }
}
