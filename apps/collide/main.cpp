// collide: which triangles of two meshes intersect (docs/architecture.md's contract).
//   collide A B [--resolution N] [--eps E] [--mode conservative|fast] [--json]
//   collide --self A [...]: pairs ia < ib of A's triangles that share no vertex
//   collide --scene FILE [--frames N] [...]: a scene (docs/scenes.md) frame by
//     frame, as a table like the paper's Table 1 or one JSON object a frame
//   collide --batch FILE [...]: one query a JSON line of FILE (docs/batch.md)
//     in one context, one JSON line out a query
//   collide A B --volume [...]: the pairs and the intersection volume of two
//     closed meshes, its bracket and (--json) its gradient (docs/volume.md)
//   --picture F.png, --export F.ply, --scene ... --picture-dir D: what a query
//     found, as pictures and coloured meshes (picture.hpp, docs/pictures.md)
// Exit status: 0 when it ran (collision or not), 2 for bad input or usage,
// 1 when the machine cannot run it (no EGL display, no OpenGL 4.5).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/version.hpp"
#include "batch.hpp"
#include "cli.hpp"
#include "picture.hpp"
#include "report.hpp"
#include "scene_run.hpp"

using namespace collide;

namespace {

constexpr int kMaxFrames = 1000000;

// Everything the command line says.
struct Arguments {
    std::string path_a, path_b, scene, batch;
    std::string translate, rotate, pose_a, pose_b, scale_a, scale_b;
    int repeat = 1, frames = 0;
    bool self = false, json = false, exit_status = false;
    bool volume = false, no_volume_gradient = false;
    PictureArguments picture;               // --picture, --picture-dir, --export
    abcd::Options options;                  // the table's options (Options::for_each_option)
    abcd::VolumeOptions volume_options;     // --volume-*: VolumeOptions::for_each_option's
    std::vector<std::string> volume_flags;  // those --volume-* flags
};

// --volume and the options of its query (abcd::VolumeOptions).
void add_volume_options(CLI::App& app, Arguments& args)
{
    app.add_flag("--volume", args.volume,
                 "the intersection volume of A and B too (closed meshes): its estimate, a bracket [lower, upper] that "
                 "holds the exact volume, its time, and with --json the gradient at every vertex and the wrenches "
                 "(docs/volume.md); with --batch, every line's default; with --scene, each frame's colliding object "
                 "pairs'");
    // The wrenches are about each mesh's pose translation here; the gradient
    // is on unless --no-volume-gradient says otherwise.
    args.volume_flags =
        add_table_options(app, args.volume_options, "volume-", "--volume: ", {"gradient", "about_a", "about_b"});
    // to_volume_options raises the bound that was not given to --volume-resolution.
    CLI::Option* most = app.get_option("--volume-max-resolution");
    most->default_str("")->description(most->get_description() +
                                       " (default: " + std::to_string(abcd::VolumeOptions{}.max_resolution) +
                                       ", or --volume-resolution where that is more)");
    app.add_flag("--no-volume-gradient", args.no_volume_gradient,
                 "--volume: the volume and bracket alone, without the gradient and the wrenches (less CPU)");
    args.volume_flags.push_back("--no-volume-gradient");
}

void add_options(CLI::App& app, Arguments& args)
{
    app.set_version_flag("--version",
                         std::string("collide ") + ABCD_VERSION_STRING + " (abcd " + abcd::version() + ")");
    app.add_option("A", args.path_a, "first mesh file (any format assimp reads)");
    app.add_option("B", args.path_b, "second mesh file (not with --self)");
    app.add_flag("--self", args.self, "self-collision of A: pairs ia < ib of triangles that share no vertex");
    // collide's reports print the GPU stages' times: to_options turns gpu_timings on.
    add_table_options(app, args.options, "", "", {"gpu_timings"});
    app.add_option("--translate-b", args.translate, "move B by X,Y,Z (after --rotate-b)");
    app.add_option("--rotate-b", args.rotate, "rotate B by DEG about the axis X,Y,Z through the origin");
    app.add_option("--pose-a", args.pose_a,
                   "A's pose as 16 numbers, row by row (translation in the last column), as --batch's pose_a; "
                   "with --self, the mesh's pose");
    app.add_option("--pose-b", args.pose_b,
                   "B's pose as 16 numbers, row by row, as --batch's pose_b (not with --rotate-b or --translate-b)");
    app.add_option("--scale-a", args.scale_a, "scale A by S, or by SX,SY,SZ along its own axes, before its pose");
    app.add_option("--scale-b", args.scale_b,
                   "scale B by S, or by SX,SY,SZ along its own axes, before --rotate-b, --translate-b or --pose-b");
    app.add_option("--repeat", args.repeat,
                   "run the query N times and report the last: the first pays for llvmpipe's shader compilation")
        ->capture_default_str()
        ->check(number_in(1, 100000, true));
    app.add_option("--scene", args.scene, "a scene file (docs/scenes.md) instead of meshes: a table of its frames")
        ->check(non_empty_path());
    app.add_option("--frames", args.frames, "with --scene: how many frames to run (default: the file's count)")
        ->check(number_in(1, kMaxFrames, true));
    app.add_option("--batch", args.batch,
                   "a file of queries, a JSON line each (docs/batch.md; - reads stdin), run in one context: one "
                   "JSON line a query; the options given here are each line's defaults")
        ->check(non_empty_path());
    app.add_flag("--exit-status", args.exit_status,
                 "exit 0 when any pair collides and 3 when none does (as grep -q for a match), for scripts; "
                 "1 and 2 keep their meanings");
    app.add_flag("--json", args.json,
                 "print one JSON object: pairs, segments, stats, options, inputs, version (--scene: one a frame, a "
                 "line each)");
    add_volume_options(app, args);
    add_picture_options(app, args.picture);
}

abcd::Options to_options(const Arguments& args)
{
    abcd::Options options = args.options;
    // The reports print the GPU stages' times; a timer costs 1 to 25 us a render.
    options.gpu_timings = true;
    return options;
}

// The volume query's options; throws abcd::InputError for a bad combination.
abcd::VolumeOptions to_volume_options(const CLI::App& app, const Arguments& args)
{
    abcd::VolumeOptions volume = args.volume_options;
    volume.gradient = !args.no_volume_gradient;
    // The library refuses a max_resolution below resolution: one asked for
    // by --volume-resolution alone raises the bound that was not given.
    if (app.count("--volume-max-resolution") == 0)
        volume.max_resolution = std::max(volume.max_resolution, volume.resolution);
    volume.validate();
    return volume;
}

// The first --volume-* option given, or nullptr.
const char* volume_option(const CLI::App& app, const Arguments& args)
{
    for (const std::string& flag : args.volume_flags)
        if (app.count(flag) > 0) return flag.c_str();
    return nullptr;
}

// --scale-a or --scale-b: one positive factor or three; throws CLI::ValidationError.
abcd::Pose scale_of(const std::string& text, const char* option)
{
    if (text.empty()) return abcd::Pose(1.0);
    const bool uniform = text.find(',') == std::string::npos;
    const auto s = numbers(text, uniform ? 1 : 3, option);
    const glm::dvec3 factors = uniform ? glm::dvec3(s[0]) : glm::dvec3(s[0], s[1], s[2]);
    if (!(factors.x > 0.0 && factors.y > 0.0 && factors.z > 0.0))
        throw CLI::ValidationError(option, "'" + text + "': a scale must be positive");
    abcd::Pose pose(1.0);
    for (int k = 0; k < 3; ++k) pose[k][k] = factors[k];
    return pose;
}

// --pose-a or --pose-b: 16 numbers, row by row; throws CLI::ValidationError.
abcd::Pose rows_of(const std::string& text, const char* option)
{
    const auto m = numbers(text, 16, option);
    return abcd::pose_from_rows(std::span<const double, 16>(m.data(), 16));
}

// A's pose from --pose-a and --scale-a; throws CLI::ValidationError.
abcd::Pose pose_of_a(const Arguments& args)
{
    const abcd::Pose pose = args.pose_a.empty() ? abcd::Pose(1.0) : rows_of(args.pose_a, "--pose-a");
    return pose * scale_of(args.scale_a, "--scale-a");
}

// B's pose from --pose-b, or --translate-b and --rotate-b, and --scale-b;
// throws CLI::ValidationError.
abcd::Pose pose_of_b(const Arguments& args)
{
    const abcd::Pose scale = scale_of(args.scale_b, "--scale-b");
    if (!args.pose_b.empty()) return rows_of(args.pose_b, "--pose-b") * scale;
    const auto t = args.translate.empty() ? std::vector<double>() : numbers(args.translate, 3, "--translate-b");
    const auto r = args.rotate.empty() ? std::vector<double>() : numbers(args.rotate, 4, "--rotate-b");
    try {
        return turn_then_move(t, r) * scale;
    } catch (const abcd::InputError& e) {
        throw CLI::ValidationError("--rotate-b", e.what());
    }
}

// A usage error, with where to read the usage.
int usage(const std::string& message)
{
    std::fprintf(stderr, "collide: %s\nsee collide --help\n", message.c_str());
    return kUsage;
}

// The exit status where the command line ends the run (--help, --version, a
// bad option); none where it goes on.
std::optional<int> parse(CLI::App& app, int argc, char** argv)
{
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --version
        return app.exit(e);
    } catch (const CLI::ExtrasError&) {
        return usage(unexpected(app, app.remaining()));
    } catch (const CLI::ParseError& e) {
        return usage(e.what());
    }
    return std::nullopt;
}

// The first option given that poses a mesh, or nullptr: --batch lines and
// scene files pose their own.
const char* pose_option(const Arguments& args)
{
    return !args.translate.empty() ? "--translate-b"
           : !args.rotate.empty()  ? "--rotate-b"
           : !args.pose_a.empty()  ? "--pose-a"
           : !args.pose_b.empty()  ? "--pose-b"
           : !args.scale_a.empty() ? "--scale-a"
           : !args.scale_b.empty() ? "--scale-b"
                                   : nullptr;
}

// Which combinations of arguments make sense; empty when they do.
std::string misuse(const CLI::App& app, const Arguments& args)
{
    if (!args.batch.empty()) {
        const char* other = !args.path_a.empty()                ? "mesh files"
                            : args.self                         ? "--self"
                            : !args.scene.empty()               ? "--scene"
                            : args.frames > 0                   ? "--frames"
                            : pose_option(args)                 ? pose_option(args)
                            : app.count("--repeat")             ? "--repeat"
                            : args.exit_status                  ? "--exit-status"
                            : !args.picture.picture.empty()     ? "--picture (--picture-dir DIR writes one a query)"
                            : !args.picture.export_path.empty() ? "--export"
                                                                : nullptr;
        if (other) return std::string("--batch takes no ") + other + " (each line says what to run)";
        return picture_misuse(args.picture, PictureUse::Batch);
    }
    // Outside --batch (where they are the defaults of lines that ask for
    // the volume), the volume's options without --volume would do nothing.
    if (!args.volume && volume_option(app, args)) return std::string(volume_option(app, args)) + " needs --volume";
    if (args.volume && args.self) return "--volume needs two meshes A and B, not --self";
    if (std::string wrong = picture_misuse(args.picture, args.scene.empty() ? PictureUse::Pair : PictureUse::Scene);
        !wrong.empty())
        return wrong;
    if (!args.scene.empty()) {
        const char* other = !args.path_a.empty()    ? "mesh files"
                            : args.self             ? "--self"
                            : pose_option(args)     ? pose_option(args)
                            : app.count("--repeat") ? "--repeat"
                            : args.exit_status      ? "--exit-status"
                                                    : nullptr;
        if (other) return std::string("--scene takes no ") + other + " (the scene file says what there is)";
        return {};
    }
    if (args.frames > 0) return "--frames needs --scene";
    if (args.path_a.empty()) return "A is required (or --scene FILE)";
    if (args.self && !args.path_b.empty()) return "--self takes one mesh, not two";
    if (!args.self && args.path_b.empty()) return "B is required (or --self for one mesh)";
    if (args.self && (!args.translate.empty() || !args.rotate.empty() || !args.pose_b.empty() || !args.scale_b.empty()))
        return "--translate-b, --rotate-b, --pose-b and --scale-b need a mesh B, not --self (--pose-a and --scale-a "
               "pose the one mesh)";
    if (!args.pose_b.empty() && (!args.translate.empty() || !args.rotate.empty()))
        return "--pose-b is the whole pose of B: give it, or --rotate-b and --translate-b, not both";
    return {};
}

// A pair of meshes (or one, with --self): the summary or one JSON object.
int run_pair(const Arguments& args, const abcd::Options& options, const abcd::VolumeOptions& volume_options,
             const abcd::Pose& pose_a, const abcd::Pose& pose_b, const abcd::PictureOptions& view)
{
    abcd::Mesh a, b;
    try {
        a = load_mesh_warning(args.path_a);
        if (!args.self) b = load_mesh_warning(args.path_b);
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return kUsage;
    }
    try {
        abcd::Context context = abcd::Context::create();
        abcd::Detector detector(context);
        abcd::Result result;
        std::optional<abcd::VolumeResult> volume;
        // Both queries before any output: a mesh the volume refuses (an
        // open one) leaves only the error, not half a report.
        for (int run = 0; run < args.repeat; ++run) {
            result =
                args.self ? detector.collide_self(a, pose_a, options) : detector.collide(a, pose_a, b, pose_b, options);
            if (args.volume) volume = detector.intersection_volume(a, pose_a, b, pose_b, volume_options);
        }
        if (args.json) {
            nlohmann::json inputs = nlohmann::json::array({input_json(args.path_a, a)});
            if (!args.self) inputs.push_back(input_json(args.path_b, b));
            write_result_json(std::cout, context, options, std::move(inputs), args.self, pose_a, pose_b, result,
                              volume ? volume_json(*volume, volume_options) : nlohmann::json());
            if (const int failed = check_stdout(); failed != 0) return failed;
        } else {
            print_summary(args.path_a, a, args.self ? args.path_a + " (itself)" : args.path_b, args.self ? a : b,
                          result, context, options);
            if (volume) print_volume(*volume, volume_options);
        }
        write_pair_outputs(args.picture, context, view, a, pose_a, b, pose_b, result, args.self,
                           volume ? &*volume : nullptr);
        if (args.exit_status && result.pairs.empty()) return kNothingCollides;
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "collide: %s\n", e.what());
        return error_status(e);
    }
    return 0;
}

}  // namespace

int run(int argc, char** argv)
{
    CLI::App app{"collide: the colliding triangle pairs of two meshes, by A-buffer collision detection"};
    Arguments args;
    add_options(app, args);
    if (const std::optional<int> status = parse(app, argc, argv)) return *status;
    if (const std::string wrong = misuse(app, args); !wrong.empty()) return usage(wrong);
    const abcd::Options options = to_options(args);
    abcd::VolumeOptions volume_options;
    try {
        options.validate();
        volume_options = to_volume_options(app, args);
    } catch (const abcd::Error& e) {
        return usage(e.what());
    }
    abcd::PictureOptions view;
    try {
        view = parse_view(args.picture);
    } catch (const CLI::ParseError& e) {
        return usage(e.what());
    }
    if (!args.batch.empty())
        return run_batch(args.batch, options, BatchVolume{args.volume, volume_options}, args.picture.picture_dir, view);
    if (!args.scene.empty())
        return run_scene(args.scene, args.frames, options, args.json, args.picture.picture_dir, view,
                         args.volume ? std::optional(volume_options) : std::nullopt);
    abcd::Pose pose_a(1.0), pose_b(1.0);
    try {
        pose_a = pose_of_a(args);
        pose_b = pose_of_b(args);
    } catch (const CLI::ParseError& e) {
        return usage(e.what());
    } catch (const abcd::InputError& e) {
        return usage(e.what());
    }
    return run_pair(args, options, volume_options, pose_a, pose_b, view);
}

int main(int argc, char** argv)
{
    int status = 0;
    try {
        status = run(argc, argv);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "collide: out of memory\n");
        return kCannotRun;
    }
    // What was written must have arrived: a full disk or a closed pipe fails.
    const int written = check_stdout();
    return written != 0 && (status == 0 || status == kNothingCollides) ? written : status;
}
