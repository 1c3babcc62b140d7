// collide --picture, --picture-dir, --export: what a query found, as an
// image rendered through collide's own context and as a coloured mesh file
// (docs/pictures.md), drawn by the library (abcd/picture.hpp).
#pragma once
#include <CLI/CLI.hpp>

#include <span>
#include <string>
#include <vector>

#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/picture.hpp"
#include "abcd/result.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"

namespace collide {

/// The options that ask for pictures and exports, as the command line gave them.
struct PictureArguments {
    std::string picture, picture_dir, export_path;
    std::string view;  // "AZ,EL" degrees; empty: chosen to show the contact
    std::string size;  // "W,H"; empty: abcd::PictureOptions's default
};

/// Registers --picture, --picture-dir, --picture-view, --picture-size and --export.
void add_picture_options(CLI::App& app, PictureArguments& args);

/// What the pictures are of: a pair (or --self), a scene's frames, a batch's queries.
enum class PictureUse { Pair, Scene, Batch };

/// Which of these options make no sense for `use`; empty when all do.
std::string picture_misuse(const PictureArguments& args, PictureUse use);

/// --picture-view and --picture-size as the library's picture options;
/// throws CLI::ValidationError.
abcd::PictureOptions parse_view(const PictureArguments& args);

/// After a query of A and B (B unused with --self): --picture (shaded by
/// `volume`'s gradient where it has one) and --export,
/// each if asked for; says on stderr which view the picture has. Throws as
/// abcd::draw, abcd::write_png and write_export do.
void write_pair_outputs(const PictureArguments& args, const abcd::Context& context, const abcd::PictureOptions& view,
                        const abcd::MeshArrays& a, const abcd::Pose& pose_a, const abcd::MeshArrays& b,
                        const abcd::Pose& pose_b, const abcd::Result& result, bool self,
                        const abcd::VolumeResult* volume);

/// Creates --picture-dir (and its parents); throws abcd::InputError when it cannot.
void make_picture_dir(const std::string& dir);

/// With --batch --picture-dir: DIR/query_%05d.png for query q, as
/// write_pair_outputs draws --picture; returns the file's path.
std::string write_query_picture(const std::string& dir, int q, const abcd::Context& context,
                                const abcd::PictureOptions& view, const abcd::MeshArrays& a, const abcd::Pose& pose_a,
                                const abcd::MeshArrays& b, const abcd::Pose& pose_b, const abcd::Result& result,
                                bool self);

/// DIR/frame_%05d.png for frame f: every object of the world, framed on all
/// of them from `view` (30,25 unless given), so that a sequence keeps its
/// direction.
void write_frame_picture(const std::string& dir, int f, const abcd::PictureOptions& view, const abcd::World& world,
                         const abcd::Frame& frame);

/// Writes the objects in world coordinates, each face in its colour, in the
/// format assimp exports for the file's extension (PLY: vertex colours).
/// Throws abcd::InputError for an unknown extension or an unwritable file.
void write_export(std::span<const abcd::PictureObject> objects, const std::string& path);

}  // namespace collide
