#include "picture.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "abcd/error.hpp"
#include "cli.hpp"

namespace collide {

void add_picture_options(CLI::App& app, PictureArguments& args)
{
    app.add_option("--picture", args.picture,
                   "write a PNG of both meshes, colliding triangles highlighted, intersection segments drawn; with "
                   "--volume, each vertex shaded instead by the length of the volume's gradient there")
        ->check(non_empty_path());
    app.add_option("--picture-dir", args.picture_dir,
                   "with --scene: write DIR/frame_00000.png, ... one picture a frame; with --batch: "
                   "DIR/query_00000.png, ... one a query (DIR is created)")
        ->check(non_empty_path());
    app.add_option("--picture-view", args.view,
                   "AZ,EL degrees: the camera's azimuth (from +z towards +x) and elevation (towards +y) seen from "
                   "what it looks at (default: of 16 views from above, the one that shows the most highlight; "
                   "--scene: 30,25)");
    app.add_option("--picture-size", args.size, "W,H pixels of the picture, 16 to 8192 each (default: 800,600)");
    app.add_option("--export", args.export_path,
                   "write both meshes in world coordinates with a colour a face (colliding ones highlighted), in "
                   "the format assimp writes for the extension (.ply: vertex colours)")
        ->check(non_empty_path());
}

std::string picture_misuse(const PictureArguments& args, PictureUse use)
{
    const bool scene = use == PictureUse::Scene;
    if (scene && !args.picture.empty()) return "--scene takes --picture-dir DIR, not --picture";
    if (scene && !args.export_path.empty()) return "--export needs meshes (A and B, or --self A), not --scene";
    if (use == PictureUse::Pair && !args.picture_dir.empty())
        return "--picture-dir needs --scene or --batch (--picture FILE for two meshes)";
    if (args.picture.empty() && args.picture_dir.empty() && (!args.view.empty() || !args.size.empty()))
        return std::string(!args.view.empty() ? "--picture-view" : "--picture-size") +
               " needs --picture FILE (or --picture-dir DIR with --scene or --batch)";
    return {};
}

abcd::PictureOptions parse_view(const PictureArguments& args)
{
    abcd::PictureOptions view;
    if (!args.size.empty()) {
        const auto size = numbers(args.size, 2, "--picture-size");
        for (const double side : size)
            if (side != std::floor(side) || side < 16 || side > 8192)
                throw CLI::ValidationError("--picture-size",
                                           "'" + args.size + "' is not two whole numbers from 16 to 8192");
        view.width = static_cast<int>(size[0]);
        view.height = static_cast<int>(size[1]);
    }
    if (!args.view.empty()) {
        const auto angles = numbers(args.view, 2, "--picture-view");
        if (std::abs(angles[1]) > 90.0)
            throw CLI::ValidationError("--picture-view", "'" + args.view + "': the elevation is not from -90 to 90");
        view.azimuth = angles[0];
        view.elevation = angles[1];
    }
    return view;
}

void write_pair_outputs(const PictureArguments& args, const abcd::Context& context, const abcd::PictureOptions& view,
                        const abcd::MeshArrays& a, const abcd::Pose& pose_a, const abcd::MeshArrays& b,
                        const abcd::Pose& pose_b, const abcd::Result& result, bool self,
                        const abcd::VolumeResult* volume)
{
    if (!args.picture.empty()) {
        // With the volume's gradient: its picture, each vertex shaded by the gradient's length.
        const bool shaded = volume != nullptr && !volume->gradient_a.empty();
        const abcd::Image image = self     ? abcd::draw_self(context, a, pose_a, result, view)
                                  : shaded ? abcd::draw(context, a, pose_a, b, pose_b, *volume, view)
                                           : abcd::draw(context, a, pose_a, b, pose_b, result, view);
        abcd::write_png(image, args.picture);
        std::fprintf(stderr, "collide: wrote %s (%dx%d, --picture-view %g,%g)\n", args.picture.c_str(), image.width,
                     image.height, image.azimuth, image.elevation);
    }
    if (args.export_path.empty()) return;
    std::vector<abcd::PictureObject> objects;
    objects.push_back(
        {a, pose_a, std::vector<bool>(a.triangles.size()), abcd::palette::kBaseA, abcd::palette::kHighlightA, {}});
    if (!self)
        objects.push_back(
            {b, pose_b, std::vector<bool>(b.triangles.size()), abcd::palette::kBaseB, abcd::palette::kHighlightB, {}});
    abcd::PictureObject& second = objects.back();  // A itself for --self: both triangles of a pair are A's
    for (const abcd::TrianglePair& p : result.pairs) {
        objects.front().hit[p.a] = true;
        second.hit[p.b] = true;
    }
    write_export(objects, args.export_path);
}

void make_picture_dir(const std::string& dir)
{
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error || !std::filesystem::is_directory(dir))
        throw abcd::InputError("--picture-dir '" + dir +
                               "': " + (error ? error.message() : std::string("not a directory")));
}

std::string write_query_picture(const std::string& dir, int q, const abcd::Context& context,
                                const abcd::PictureOptions& view, const abcd::MeshArrays& a, const abcd::Pose& pose_a,
                                const abcd::MeshArrays& b, const abcd::Pose& pose_b, const abcd::Result& result,
                                bool self)
{
    char name[32];
    std::snprintf(name, sizeof name, "query_%05d.png", q);
    const std::string path = (std::filesystem::path(dir) / name).string();
    abcd::write_png(self ? abcd::draw_self(context, a, pose_a, result, view)
                         : abcd::draw(context, a, pose_a, b, pose_b, result, view),
                    path);
    return path;
}

void write_frame_picture(const std::string& dir, int f, const abcd::PictureOptions& view, const abcd::World& world,
                         const abcd::Frame& frame)
{
    abcd::PictureOptions fixed = view;
    if (!fixed.azimuth) fixed.azimuth = 30.0, fixed.elevation = 25.0;
    fixed.frame_contact = false;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    abcd::write_png(world.draw(frame, fixed), (std::filesystem::path(dir) / name).string());
}

}  // namespace collide
