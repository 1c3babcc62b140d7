#include "gl/gl_state.hpp"

#include <cstddef>
#include <string>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/gpu_layout.hpp"

namespace abcd::detail {

namespace {

struct Capability {
    GLenum name;
    bool off_on_entry;  // the stages rely on it being off and do not say so
};

constexpr Capability kCapabilities[] = {
    {GL_MULTISAMPLE, false},
    {GL_DEPTH_TEST, false},
    {GL_CULL_FACE, false},
    {GL_SAMPLE_MASK, true},
    {GL_STENCIL_TEST, true},
    // Discard also drops clears, and the A-buffer's clear comes first.
    {GL_RASTERIZER_DISCARD, true},
    // A logic op applies to the integer A-buffer layers.
    {GL_COLOR_LOGIC_OP, true},
    // Stencil routing needs each fragment to reach every sample the mask
    // lets through, with its coverage unchanged.
    {GL_SAMPLE_SHADING, true},
    {GL_SAMPLE_ALPHA_TO_COVERAGE, true},
    {GL_SAMPLE_COVERAGE, true},
};

constexpr GLenum kTextureTargets[] = {GL_TEXTURE_2D, GL_TEXTURE_2D_MULTISAMPLE, GL_TEXTURE_2D_MULTISAMPLE_ARRAY};
constexpr GLenum kTextureBindings[] = {GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_2D_MULTISAMPLE,
                                       GL_TEXTURE_BINDING_2D_MULTISAMPLE_ARRAY};

GLint get(GLenum name)
{
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

GLint get(GLenum name, GLuint index)
{
    GLint value = 0;
    glGetIntegeri_v(name, index, &value);
    return value;
}

GLint64 get64(GLenum name, GLuint index)
{
    GLint64 value = 0;
    glGetInteger64i_v(name, index, &value);
    return value;
}

void bind_range(GLenum target, GLuint index, GLint buffer, GLint64 start, GLint64 size)
{
    if (buffer == 0 || size == 0)
        glBindBufferBase(target, index, static_cast<GLuint>(buffer));
    else
        glBindBufferRange(target, index, static_cast<GLuint>(buffer), static_cast<GLintptr>(start),
                          static_cast<GLsizeiptr>(size));
}

void set_enabled(GLenum capability, GLboolean on)
{
    if (on)
        glEnable(capability);
    else
        glDisable(capability);
}

void set_enabled(GLenum capability, GLuint index, GLboolean on)
{
    if (on)
        glEnablei(capability, index);
    else
        glDisablei(capability, index);
}

// Queries whose counts the library's draws and dispatches would change.
constexpr struct {
    GLenum target;
    const char* name;
    bool indexed;  // one per vertex stream
} kQueries[] = {
    {GL_SAMPLES_PASSED, "GL_SAMPLES_PASSED", false},
    {GL_ANY_SAMPLES_PASSED, "GL_ANY_SAMPLES_PASSED", false},
    {GL_ANY_SAMPLES_PASSED_CONSERVATIVE, "GL_ANY_SAMPLES_PASSED_CONSERVATIVE", false},
    {GL_TIME_ELAPSED, "GL_TIME_ELAPSED", false},
    {GL_PRIMITIVES_GENERATED, "GL_PRIMITIVES_GENERATED", true},
    {GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, "GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN", true},
};

// What the caller has running that the library cannot work beside: an
// active query (its count would take in the library's work, and some of the
// library's own would fail to begin) or transform feedback that is active
// and not paused (the library's draws would be captured into the caller's
// buffers). Empty when there is none.
std::string caller_activity()
{
    GLint streams = 1;
    glGetIntegerv(GL_MAX_VERTEX_STREAMS, &streams);
    for (const auto& q : kQueries)
        for (GLint index = 0; index < (q.indexed ? streams : 1); ++index) {
            GLint current = 0;
            glGetQueryIndexediv(q.target, static_cast<GLuint>(index), GL_CURRENT_QUERY, &current);
            if (current != 0) return std::string("a ") + q.name + " query (" + std::to_string(current) + ") is active";
        }
    GLboolean active = GL_FALSE, paused = GL_FALSE;
    glGetBooleanv(GL_TRANSFORM_FEEDBACK_ACTIVE, &active);
    glGetBooleanv(GL_TRANSFORM_FEEDBACK_PAUSED, &paused);
    if (active && !paused) return "transform feedback is active and not paused";
    return {};
}

// Errors the caller left pending: GL keeps at most one flag per kind.
std::vector<GLenum> take_errors()
{
    std::vector<GLenum> errors;
    for (int k = 0; k < 8; ++k) {
        const GLenum e = glGetError();
        if (e == GL_NO_ERROR) break;
        errors.push_back(e);
    }
    return errors;
}

// Raises each of `errors` again with a call that has no other effect, so
// that the caller's glGetError finds what it left; the kinds no call can
// raise harmlessly are logged.
void give_back(const std::vector<GLenum>& errors)
{
    for (const GLenum e : errors) {
        switch (e) {
        case GL_INVALID_ENUM:
            glEnable(GL_NONE);
            break;
        case GL_INVALID_VALUE:
            glLineWidth(-1.0f);
            break;
        case GL_INVALID_OPERATION:
            glEndQuery(GL_TIME_ELAPSED);  // none is active: caller_activity() saw to it
            break;
        case GL_STACK_UNDERFLOW:
            if (GLint depth = 0; glGetIntegerv(GL_DEBUG_GROUP_STACK_DEPTH, &depth), depth <= 1) {
                glPopDebugGroup();
                break;
            }
            [[fallthrough]];
        default:
            log(LogLevel::Warning, "a GL error the caller left pending (GL error " + std::to_string(e) +
                                       ") was cleared by abcd's call and cannot be raised again");
        }
    }
}

}  // namespace

GlStateGuard::GlStateGuard()
{
    caller_errors_ = take_errors();
    if (const std::string activity = caller_activity(); !activity.empty()) {
        give_back(caller_errors_);
        throw Error("the caller's GL context is busy: " + activity +
                    "; end it (or pause transform feedback) before calling abcd, whose draws it would count or "
                    "capture");
    }
    program_ = get(GL_CURRENT_PROGRAM);
    vertex_array_ = get(GL_VERTEX_ARRAY_BINDING);
    draw_framebuffer_ = get(GL_DRAW_FRAMEBUFFER_BINDING);
    read_framebuffer_ = get(GL_READ_FRAMEBUFFER_BINDING);
    query_buffer_ = get(GL_QUERY_BUFFER_BINDING);
    storage_buffer_ = get(GL_SHADER_STORAGE_BUFFER_BINDING);
    storage_.resize(gpu::kBindingCount);
    for (GLuint i = 0; i < gpu::kBindingCount; ++i)
        storage_[i] = {get(GL_SHADER_STORAGE_BUFFER_BINDING, i), get64(GL_SHADER_STORAGE_BUFFER_START, i),
                       get64(GL_SHADER_STORAGE_BUFFER_SIZE, i)};

    // The feedback stage binds buffer 0 of whatever object is bound: bind
    // the default one so that the caller's object is never written to.
    transform_feedback_ = get(GL_TRANSFORM_FEEDBACK_BINDING);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
    feedback_buffer_ = get(GL_TRANSFORM_FEEDBACK_BUFFER_BINDING);
    feedback_range_ = {get(GL_TRANSFORM_FEEDBACK_BUFFER_BINDING, gpu::kFeedbackBuffer),
                       get64(GL_TRANSFORM_FEEDBACK_BUFFER_START, gpu::kFeedbackBuffer),
                       get64(GL_TRANSFORM_FEEDBACK_BUFFER_SIZE, gpu::kFeedbackBuffer)};

    image_.texture = get(GL_IMAGE_BINDING_NAME, gpu::kImageCounts);
    image_.level = get(GL_IMAGE_BINDING_LEVEL, gpu::kImageCounts);
    image_.layer = get(GL_IMAGE_BINDING_LAYER, gpu::kImageCounts);
    image_.access = get(GL_IMAGE_BINDING_ACCESS, gpu::kImageCounts);
    image_.format = get(GL_IMAGE_BINDING_FORMAT, gpu::kImageCounts);
    glGetBooleani_v(GL_IMAGE_BINDING_LAYERED, gpu::kImageCounts, &image_.layered);

    // Texture bindings per unit are only readable through the active unit.
    active_texture_ = get(GL_ACTIVE_TEXTURE);
    for (int u = 0; u < kTextureUnits; ++u) {
        glActiveTexture(GL_TEXTURE0 + u);
        for (std::size_t t = 0; t < std::size(kTextureBindings); ++t) units_[u].textures[t] = get(kTextureBindings[t]);
        units_[u].sampler = get(GL_SAMPLER_BINDING);
    }
    glActiveTexture(static_cast<GLenum>(active_texture_));

    enabled_.reserve(std::size(kCapabilities));
    for (const Capability& capability : kCapabilities) enabled_.push_back(glIsEnabled(capability.name));
    const auto viewports = static_cast<GLuint>(get(GL_MAX_VIEWPORTS));
    viewports_.resize(4 * viewports);
    scissors_.resize(4 * viewports);
    scissor_test_.resize(viewports);
    for (GLuint v = 0; v < viewports; ++v) {
        glGetFloati_v(GL_VIEWPORT, v, &viewports_[4 * v]);
        glGetIntegeri_v(GL_SCISSOR_BOX, v, &scissors_[4 * v]);
        scissor_test_[v] = glIsEnabledi(GL_SCISSOR_TEST, v);
    }
    blend_.resize(static_cast<std::size_t>(get(GL_MAX_DRAW_BUFFERS)));
    for (GLuint b = 0; b < blend_.size(); ++b) blend_[b] = glIsEnabledi(GL_BLEND, b);

    const GLenum faces[2][7] = {
        {GL_STENCIL_FUNC, GL_STENCIL_REF, GL_STENCIL_VALUE_MASK, GL_STENCIL_WRITEMASK, GL_STENCIL_FAIL,
         GL_STENCIL_PASS_DEPTH_FAIL, GL_STENCIL_PASS_DEPTH_PASS},
        {GL_STENCIL_BACK_FUNC, GL_STENCIL_BACK_REF, GL_STENCIL_BACK_VALUE_MASK, GL_STENCIL_BACK_WRITEMASK,
         GL_STENCIL_BACK_FAIL, GL_STENCIL_BACK_PASS_DEPTH_FAIL, GL_STENCIL_BACK_PASS_DEPTH_PASS},
    };
    for (int f = 0; f < 2; ++f) {
        stencil_func_[f] = get(faces[f][0]);
        stencil_ref_[f] = get(faces[f][1]);
        stencil_value_mask_[f] = get(faces[f][2]);
        stencil_writemask_[f] = get(faces[f][3]);
        stencil_fail_[f] = get(faces[f][4]);
        stencil_depth_fail_[f] = get(faces[f][5]);
        stencil_depth_pass_[f] = get(faces[f][6]);
    }
    glGetBooleani_v(GL_COLOR_WRITEMASK, 0, colour_mask_.data());
    sample_mask_ = get(GL_SAMPLE_MASK_VALUE, 0);
    // Core profile: one mode for both faces (the query returns it twice).
    GLint polygon_mode[2] = {GL_FILL, GL_FILL};
    glGetIntegerv(GL_POLYGON_MODE, polygon_mode);
    polygon_mode_ = polygon_mode[0];
    clip_origin_ = get(GL_CLIP_ORIGIN);
    clip_depth_ = get(GL_CLIP_DEPTH_MODE);

    // The state the stages assume (see the header).
    for (const Capability& capability : kCapabilities)
        if (capability.off_on_entry) glDisable(capability.name);
    glDisable(GL_SCISSOR_TEST);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    glBindBuffer(GL_QUERY_BUFFER, 0);
    for (int u = 0; u < kTextureUnits; ++u) glBindSampler(static_cast<GLuint>(u), 0);
}

GlStateGuard::~GlStateGuard()
{
    // A program deleted while current stays usable only until it is
    // unbound, which the stages just did: GL would give none back either.
    const auto program = static_cast<GLuint>(program_);
    glUseProgram(program != 0 && glIsProgram(program) ? program : 0);
    glBindVertexArray(static_cast<GLuint>(vertex_array_));
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(draw_framebuffer_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_framebuffer_));
    glBindBuffer(GL_QUERY_BUFFER, static_cast<GLuint>(query_buffer_));
    // Indexed binds also set the generic point: it goes last.
    for (GLuint i = 0; i < gpu::kBindingCount; ++i)
        bind_range(GL_SHADER_STORAGE_BUFFER, i, storage_[i].buffer, storage_[i].start, storage_[i].size);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, static_cast<GLuint>(storage_buffer_));
    bind_range(GL_TRANSFORM_FEEDBACK_BUFFER, gpu::kFeedbackBuffer, feedback_range_.buffer, feedback_range_.start,
               feedback_range_.size);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLuint>(feedback_buffer_));
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, static_cast<GLuint>(transform_feedback_));

    glBindImageTexture(gpu::kImageCounts, static_cast<GLuint>(image_.texture), image_.level, image_.layered,
                       image_.layer, static_cast<GLenum>(image_.access), static_cast<GLenum>(image_.format));
    // glBindTextureUnit would clear the unit's other targets: bind per target.
    for (int u = 0; u < kTextureUnits; ++u) {
        glActiveTexture(GL_TEXTURE0 + u);
        for (std::size_t t = 0; t < std::size(kTextureTargets); ++t)
            glBindTexture(kTextureTargets[t], static_cast<GLuint>(units_[u].textures[t]));
        glBindSampler(static_cast<GLuint>(u), static_cast<GLuint>(units_[u].sampler));
    }
    glActiveTexture(static_cast<GLenum>(active_texture_));

    for (std::size_t c = 0; c < std::size(kCapabilities); ++c) set_enabled(kCapabilities[c].name, enabled_[c]);
    const auto viewports = static_cast<GLsizei>(scissor_test_.size());
    glViewportArrayv(0, viewports, viewports_.data());
    glScissorArrayv(0, viewports, scissors_.data());
    for (GLuint v = 0; v < scissor_test_.size(); ++v) set_enabled(GL_SCISSOR_TEST, v, scissor_test_[v]);
    for (GLuint b = 0; b < blend_.size(); ++b) set_enabled(GL_BLEND, b, blend_[b]);

    const GLenum faces[2] = {GL_FRONT, GL_BACK};
    for (int f = 0; f < 2; ++f) {
        glStencilFuncSeparate(faces[f], static_cast<GLenum>(stencil_func_[f]), stencil_ref_[f],
                              static_cast<GLuint>(stencil_value_mask_[f]));
        glStencilOpSeparate(faces[f], static_cast<GLenum>(stencil_fail_[f]),
                            static_cast<GLenum>(stencil_depth_fail_[f]), static_cast<GLenum>(stencil_depth_pass_[f]));
        glStencilMaskSeparate(faces[f], static_cast<GLuint>(stencil_writemask_[f]));
    }
    glColorMaski(0, colour_mask_[0], colour_mask_[1], colour_mask_[2], colour_mask_[3]);
    glSampleMaski(0, static_cast<GLbitfield>(sample_mask_));
    glPolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(polygon_mode_));
    glClipControl(static_cast<GLenum>(clip_origin_), static_cast<GLenum>(clip_depth_));
    // The library's own errors were raised and taken by check_errors; any
    // left are its to clear, not the caller's to find.
    take_errors();
    give_back(caller_errors_);
}

}  // namespace abcd::detail
