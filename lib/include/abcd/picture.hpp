// abcd: pictures of what a query found, rendered by the library on its
// context: the meshes shaded, their colliding triangles highlighted, the
// intersection segments drawn on top (docs/pictures.md).
#pragma once
#include "abcd/export.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "abcd/context.hpp"
#include "abcd/mesh.hpp"
#include "abcd/pose.hpp"
#include "abcd/result.hpp"
#include "abcd/volume.hpp"

namespace abcd {

/// The colours, as RGB in [0, 1]. Shading scales a colour by a factor in
/// [kAmbient, 1], so that a surface keeps the hue and saturation given here:
/// a picture's highlight can be told from the rest by its pixels.
namespace palette {
inline constexpr glm::vec3 kBackground{1.0f, 1.0f, 1.0f};
inline constexpr glm::vec3 kBaseA{0.55f, 0.62f, 0.74f};       // grey-blue
inline constexpr glm::vec3 kBaseB{0.78f, 0.72f, 0.60f};       // grey-beige
inline constexpr glm::vec3 kHighlightA{0.90f, 0.12f, 0.10f};  // red
inline constexpr glm::vec3 kHighlightB{0.10f, 0.70f, 0.20f};  // green
inline constexpr glm::vec3 kSegment{0.05f, 0.05f, 0.05f};     // near black, over both highlights
inline constexpr glm::vec3 kRoi{0.45f, 0.45f, 0.45f};         // debug_draw: the region of interest
inline constexpr glm::vec3 kCell{0.20f, 0.40f, 0.90f};        // debug_draw: the views' cells
inline constexpr float kAmbient = 0.35f;
}  // namespace palette

/// One object as drawn: its mesh (read in place during the call), its pose,
/// which of its triangles to highlight and its two colours.
struct PictureObject {
    MeshArrays mesh;
    Pose pose{1.0};
    std::vector<bool> hit;  ///< per triangle; empty: none highlighted
    glm::vec3 base = palette::kBaseA, highlight = palette::kHighlightA;
    /// Per vertex, 0 to 1: the vertex's colour from `base` (0) to
    /// `highlight` (1), blended across each face; where it is given, `hit`
    /// is not drawn. Empty: colours by `hit`. A vertex above 0 counts as
    /// contact for the framing and the camera.
    std::vector<float> shade;
};

/// How a picture is taken. Defaults: 800 x 600, the camera chosen to show
/// the contact.
struct PictureOptions {
    /// The camera's azimuth (degrees from +z towards +x) and elevation
    /// (towards +y, -90 to 90), seen from what it frames. Both unset: of 16
    /// views from above, the one that shows the most highlighted surface
    /// (30, 25 where nothing is highlighted). Set one, set both.
    std::optional<double> azimuth, elevation;
    int width = 800, height = 600;  ///< pixels, 16 to 8192 each
    /// Frame the highlighted triangles with at least half of everything's
    /// extent around them; false: frame everything (a scene's frames, so
    /// that a sequence keeps its framing).
    bool frame_contact = true;

    /// Throws abcd::InputError naming the field that is out of range.
    void validate() const;
};

/// An RGBA image, 8 bits a channel, rows top first.
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;         ///< width * height * 4 bytes
    double azimuth = 0.0, elevation = 0.0;  ///< the view it was drawn from

    /// The pixel at column x, row y (0: top), as {r, g, b, a}.
    const std::uint8_t* at(int x, int y) const { return rgba.data() + (std::size_t(y) * width + x) * 4; }
};

/// Renders `objects` and `segments` (world coordinates) on `context`, which
/// must be current on this thread; an adopted context's GL state is given
/// back as it was. Throws abcd::InputError for a bad mesh or option,
/// abcd::Error for a GL failure or a context that is not current.
ABCD_API Image draw(const Context& context, std::span<const PictureObject> objects, std::span<const Segment> segments,
                    const PictureOptions& options = {});

/// The picture of a Detector query: `a` in A's colours, `b` in B's, the
/// result's pairs highlighted and its segments drawn.
ABCD_API Image draw(const Context& context, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b,
                    const Pose& pose_b, const Result& result, const PictureOptions& options = {});

/// The picture of an intersection volume (abcd/volume.hpp): each vertex of
/// `a` and `b` shaded from its base colour to its highlight by the length
/// of its gradient, relative to the longest of both meshes' (a vertex that
/// does not move the volume keeps its base colour). Throws
/// abcd::InputError for a result without its gradient (VolumeOptions::gradient)
/// or one whose gradients do not match the meshes.
ABCD_API Image draw(const Context& context, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b,
                    const Pose& pose_b, const VolumeResult& volume, const PictureOptions& options = {});

/// The picture of a self-collision query: both triangles of each pair in A's highlight.
ABCD_API Image draw_self(const Context& context, const MeshArrays& mesh, const Pose& pose, const Result& result,
                         const PictureOptions& options = {});

/// Writes `image` as an 8-bit RGB PNG (alpha dropped: every pixel drawn is
/// opaque). Throws abcd::InputError naming the file and the reason when it
/// cannot be written, or for an image whose size does not match its pixels.
ABCD_API void write_png(const Image& image, const std::string& path);

}  // namespace abcd
