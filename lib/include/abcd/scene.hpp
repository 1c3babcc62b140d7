// abcd: scenes read from JSON files: objects (mesh files or procedural
// shapes) and their kinematic motion, deformation and tearing over frames.
#pragma once
#include "abcd/export.hpp"

#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "abcd/world.hpp"

namespace abcd {

/// One object of a scene at one frame.
struct SceneObject {
    std::string name;
    Pose pose{1.0};
    MeshView mesh;              ///< its own frame; valid until the scene's next frame() or apply()
    bool deformed = true;       ///< positions differ from the frame before (always at frame 0)
    bool retopologized = true;  ///< triangles differ from the frame before (always at frame 0)
    bool self_collision = false;
};

/// A scene file: objects and where they are at each frame, as functions of
/// time t = frame * dt (falling, rotating, moving, a travelling sine wave, a
/// fold, a tear; no physics). The format is in docs/scenes.md. Move-only.
class ABCD_API Scene {
public:
    /// Reads a scene file; mesh paths in it are relative to the file.
    /// Throws abcd::Error naming the file and the first bad field (bad JSON,
    /// an unknown key, shape or motion, a mesh that does not load, a count
    /// or size out of range, ...).
    static Scene load(const std::filesystem::path& file);

    Scene(Scene&&) noexcept;
    Scene& operator=(Scene&&) noexcept;
    ~Scene();

    const std::string& name() const;         ///< the file's "name", else its stem
    const std::string& description() const;  ///< what the scene shows ("" if the file says nothing)
    int frames() const;                      ///< frames the file asks for
    double dt() const;                       ///< seconds per frame
    std::size_t size() const;                ///< objects (copies counted)

    /// Every object at frame f >= 0 (frames past frames() go on in time), in
    /// scene order: pose, current mesh, and whether its positions or
    /// triangles changed since frame f - 1 (both true at f = 0). Views stay
    /// valid until the next frame() or apply(). Throws abcd::Error for f < 0.
    std::span<const SceneObject> frame(int f);

    /// Brings `world` to frame f. The first call for a world adds every
    /// object (ids in scene order); later calls with the same world set the
    /// poses, positions (deformation) and triangles (tearing) that differ
    /// from the frame applied before, in any order of frames. A scene follows
    /// one world at a time: a call with another world adds everything there.
    void apply(int f, World& world);

private:
    struct Impl;
    explicit Scene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace abcd
