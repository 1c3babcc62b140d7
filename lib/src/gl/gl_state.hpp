// The caller's GL state, saved on entry to a public call and restored on exit,
// so that a context adopted from the caller (Context::adopt_current) is left
// as it was found.
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <vector>

#include "gl/gpu_layout.hpp"

namespace abcd::detail {

/// Saves on construction, and restores on destruction (also when a query
/// throws), every piece of context state the library's stages change:
///   - bindings: current program, vertex array, draw and read framebuffers,
///     transform feedback object, shader storage buffers (the generic point
///     and indexed points 0..gpu::kBindingCount-1 with their ranges), the
///     default transform feedback object's buffer 0 (range) and generic point,
///     the query buffer, image unit 0 (texture, level, layering, access,
///     format), texture units 0 and 1 for the 2D, 2D multisample and 2D
///     multisample array targets, the samplers of units 0 and 1, the active
///     texture unit;
///   - enables: GL_MULTISAMPLE, GL_SAMPLE_MASK, GL_STENCIL_TEST,
///     GL_DEPTH_TEST, GL_CULL_FACE, GL_RASTERIZER_DISCARD, GL_COLOR_LOGIC_OP,
///     GL_SAMPLE_SHADING, GL_SAMPLE_ALPHA_TO_COVERAGE, GL_SAMPLE_COVERAGE;
///     GL_SCISSOR_TEST of every viewport and GL_BLEND of every draw buffer
///     (glEnable and glDisable set them all);
///   - values: every viewport and scissor box (glViewport and glScissor set
///     them all), front and back stencil function, reference, masks and
///     operations, colour write mask 0, sample mask word 0, polygon mode,
///     clip control (origin and depth mode).
/// Nothing else is touched: buffers, textures and framebuffers are filled
/// through direct state access, clears of the library's framebuffers go
/// through glClearNamedFramebuffer*, and pixel pack state is used only by
/// test-only reads. The queries the library begins it also ends.
///
/// After saving, the guard also sets the state the stages rely on but do not
/// set themselves, so that the caller's state cannot change what a query
/// finds: no rasterizer discard, scissor, stencil or sample mask until a
/// stage enables them, no logic op, sample shading or coverage tricks,
/// colour mask 0 all on, filled polygons, GL's default clip control, no
/// query buffer (timer and feedback counts are read to client memory), no
/// samplers on units 0 and 1 (the integer counts texture would be incomplete
/// under a linear one) and the default transform feedback object.
///
/// Errors the caller left pending are taken on entry (so that the library's
/// own checks see only its own) and raised again on exit with calls that
/// have no other effect. A caller's active query (samples, primitives,
/// time) or unpaused transform feedback would count or capture the
/// library's work: the constructor throws abcd::Error for them, changing
/// nothing.
///
/// The context must be current; not copyable or movable (it belongs to one scope).
class GlStateGuard {
public:
    GlStateGuard();
    ~GlStateGuard();
    GlStateGuard(const GlStateGuard&) = delete;
    GlStateGuard& operator=(const GlStateGuard&) = delete;

    /// The texture units the library binds (glBindTextureUnit).
    static constexpr int kTextureUnits = gpu::kTextureUnitCount;

private:
    struct Range {
        GLint buffer = 0;
        GLint64 start = 0, size = 0;  // size 0: bound whole (glBindBufferBase)
    };
    struct Image {
        GLint texture = 0, level = 0, layer = 0, access = 0, format = 0;
        GLboolean layered = GL_FALSE;
    };
    struct Unit {
        std::array<GLint, 3> textures{};  // kTextureTargets' bindings
        GLint sampler = 0;
    };

    GLint program_ = 0, vertex_array_ = 0, draw_framebuffer_ = 0, read_framebuffer_ = 0;
    GLint transform_feedback_ = 0, feedback_buffer_ = 0, storage_buffer_ = 0, query_buffer_ = 0;
    GLint active_texture_ = 0;
    Range feedback_range_;
    std::vector<Range> storage_;
    Image image_;
    std::array<Unit, kTextureUnits> units_;
    std::vector<GLboolean> enabled_;               // kCapabilities, in order
    std::vector<GLboolean> scissor_test_, blend_;  // per viewport, per draw buffer
    std::vector<GLfloat> viewports_;               // x, y, width, height per viewport
    std::vector<GLint> scissors_;                  // x, y, width, height per viewport
    std::array<GLint, 2> stencil_func_{}, stencil_ref_{}, stencil_value_mask_{}, stencil_writemask_{};
    std::array<GLint, 2> stencil_fail_{}, stencil_depth_fail_{}, stencil_depth_pass_{};  // front, back
    std::array<GLboolean, 4> colour_mask_{};
    GLint sample_mask_ = 0, polygon_mode_ = 0, clip_origin_ = 0, clip_depth_ = 0;
    std::vector<GLenum> caller_errors_;  ///< pending on entry, raised again on exit
};

}  // namespace abcd::detail
