// collide --scene: a scene file's frames, one after another in one World.
#pragma once
#include <optional>
#include <string>

#include "abcd/options.hpp"
#include "abcd/volume.hpp"
#include "picture.hpp"

namespace collide {

/// Prints a table like the paper's Table 1 (or one JSON object a frame) and
/// returns collide's exit status. Scene errors are bad input (2), GL
/// failures cannot run (1), Ctrl-C ends after the current frame (130).
/// A `picture_dir` gets a picture a frame (picture.hpp), seen from `view`.
/// A `volume` adds each frame's intersection volumes of its colliding
/// object pairs (World::intersection_volumes): summed in the table, a pair's
/// in its JSON line; an object that is not closed is bad input (2).
int run_scene(const std::string& path, int frames, const abcd::Options& options, bool json,
              const std::string& picture_dir, const abcd::PictureOptions& view,
              const std::optional<abcd::VolumeOptions>& volume);

}  // namespace collide
