// collide --picture, --picture-dir, --export: what a query found, as an
// image rendered through collide's own context and as a coloured mesh file
// (docs/pictures.md).
#pragma once
#include <CLI/CLI.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/result.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"
#include "palette.hpp"

namespace collide {

/// The options that ask for pictures and exports, as the command line gave them.
struct PictureArguments {
    std::string picture, picture_dir, export_path;
    std::string view;  // "AZ,EL" degrees; empty: chosen to show the contact
    std::string size;  // "W,H"; empty: View's default
};

/// Registers --picture, --picture-dir, --picture-view, --picture-size and --export.
void add_picture_options(CLI::App& app, PictureArguments& args);

/// Which of these options make no sense with or without --scene; empty when all do.
std::string picture_misuse(const PictureArguments& args, bool scene);

/// Where the camera looks from (degrees; y is up) and the image's size.
struct View {
    std::optional<double> azimuth, elevation;  // unset: the view that shows the most highlight
    int width = 800, height = 600;
};

/// --picture-view and --picture-size; throws CLI::ValidationError.
View parse_view(const PictureArguments& args);

/// One object as drawn and exported: its mesh, its pose, which of its
/// triangles collide and its two colours.
struct Object {
    abcd::MeshView mesh;
    abcd::Pose pose{1.0};
    std::vector<bool> hit;  // per triangle
    glm::vec3 base{0.0f}, highlight{0.0f};
};

/// After a query of A and B (B unused with --self): --picture and --export,
/// each if asked for; says on stderr which view the picture has. Throws as
/// write_picture and write_export do.
void write_pair_outputs(const PictureArguments& args, const View& view, abcd::MeshView a, abcd::MeshView b,
                        const abcd::Pose& pose_b, const abcd::Result& result, bool self);

/// Creates --picture-dir (and its parents); throws abcd::InputError when it cannot.
void make_picture_dir(const std::string& dir);

/// DIR/frame_%05d.png for frame f: every object of the scene at that frame,
/// framed on all of them from `view` (30,25 unless given), so that a
/// sequence keeps its direction.
void write_frame_picture(const std::string& dir, int f, const View& view, std::span<const abcd::SceneObject> objects,
                         const abcd::Frame& frame);

/// Renders the objects, their colliding triangles highlighted, and the
/// segments (world coordinates) as lines on top, into a PNG file at `path`,
/// framed on the colliding triangles (`frame_contact` and some collide) or
/// on everything. Returns the view used. Needs a current OpenGL 4.5
/// context. Throws abcd::InputError when the file cannot be written,
/// abcd::Error for a GL failure.
View write_picture(std::span<const Object> objects, std::span<const abcd::Segment> segments, const View& view,
                   bool frame_contact, const std::string& path);

/// Writes the objects in world coordinates, each face in its colour, in the
/// format assimp exports for the file's extension (PLY: vertex colours).
/// Throws abcd::InputError for an unknown extension or an unwritable file.
void write_export(std::span<const Object> objects, const std::string& path);

}  // namespace collide
