#include "gl/gl_state.hpp"

#include <cstddef>
#include <string>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/context_binding.hpp"
#include "gl/gpu_layout.hpp"

namespace abcd::detail {

namespace {

using Values = StateItem::Values;

GLint get(GLenum name)
{
    GLint value = 0;
    glGetIntegerv(name, &value);
    return value;
}

// The item's values as GL gives them (at most 4).
Values integers(GLenum name, int count = 1)
{
    GLint64 values[4] = {};
    glGetInteger64v(name, values);
    return Values(values, values + count);
}

void push(Values& values, GLenum name, GLuint index)
{
    GLint64 value = 0;
    glGetInteger64i_v(name, index, &value);
    values.push_back(static_cast<double>(value));
}

// Per viewport, per draw buffer, per clip plane: as many as GL has.
GLuint count(GLenum limit) { return static_cast<GLuint>(get(limit)); }

// Through 64 bits: GL may give an all-ones mask as -1.
GLuint name(double value) { return static_cast<GLuint>(static_cast<GLint64>(value)); }
GLenum enumerant(double value) { return static_cast<GLenum>(static_cast<GLint64>(value)); }
GLint integer(double value) { return static_cast<GLint>(static_cast<GLint64>(value)); }

void set_enabled(GLenum capability, bool on)
{
    if (on)
        glEnable(capability);
    else
        glDisable(capability);
}

void set_enabled(GLenum capability, GLuint index, bool on)
{
    if (on)
        glEnablei(capability, index);
    else
        glDisablei(capability, index);
}

void bind_range(GLenum target, GLuint index, double buffer, double start, double size)
{
    if (buffer == 0 || size == 0)  // size 0: bound whole (glBindBufferBase)
        glBindBufferBase(target, index, name(buffer));
    else
        glBindBufferRange(target, index, name(buffer), static_cast<GLintptr>(start), static_cast<GLsizeiptr>(size));
}

// A capability, enabled or not: reset to off, to on, or left to the stages.
enum class Reset { Off, On, ByStages };

template <GLenum Capability, Reset R>
constexpr void (*capability_reset())()
{
    if constexpr (R == Reset::Off)
        return [] { glDisable(Capability); };
    else if constexpr (R == Reset::On)
        return [] { glEnable(Capability); };
    else
        return nullptr;
}

template <GLenum Capability, Reset R>
constexpr StateItem capability(const char* label)
{
    return {label, [] { return Values{static_cast<double>(glIsEnabled(Capability))}; },
            [](const Values& v) { set_enabled(Capability, v[0] != 0); }, capability_reset<Capability, R>()};
}

constexpr GLenum kTextureTargets[] = {GL_TEXTURE_2D, GL_TEXTURE_2D_MULTISAMPLE, GL_TEXTURE_2D_MULTISAMPLE_ARRAY};
constexpr GLenum kTextureBindings[] = {GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_2D_MULTISAMPLE,
                                       GL_TEXTURE_BINDING_2D_MULTISAMPLE_ARRAY};

// Per texture unit the library uses, read through the active unit (texture
// and sampler bindings are readable no other way), which is kept.
template <typename Read>
Values per_unit(Read read)
{
    Values values;
    const GLint active = get(GL_ACTIVE_TEXTURE);
    for (GLuint u = 0; u < gpu::kTextureUnitCount; ++u) {
        glActiveTexture(GL_TEXTURE0 + u);
        read(values);
    }
    glActiveTexture(static_cast<GLenum>(active));
    return values;
}

constexpr GLenum kStencilFront[] = {GL_STENCIL_FUNC,           GL_STENCIL_REF,  GL_STENCIL_VALUE_MASK,
                                    GL_STENCIL_WRITEMASK,      GL_STENCIL_FAIL, GL_STENCIL_PASS_DEPTH_FAIL,
                                    GL_STENCIL_PASS_DEPTH_PASS};
constexpr GLenum kStencilBack[] = {GL_STENCIL_BACK_FUNC,           GL_STENCIL_BACK_REF,
                                   GL_STENCIL_BACK_VALUE_MASK,     GL_STENCIL_BACK_WRITEMASK,
                                   GL_STENCIL_BACK_FAIL,           GL_STENCIL_BACK_PASS_DEPTH_FAIL,
                                   GL_STENCIL_BACK_PASS_DEPTH_PASS};

template <const GLenum (&Names)[7]>
Values stencil()
{
    Values values;
    for (const GLenum n : Names) values.push_back(integers(n)[0]);
    return values;
}

template <GLenum Face>
void set_stencil(const Values& v)
{
    glStencilFuncSeparate(Face, enumerant(v[0]), integer(v[1]), name(v[2]));
    glStencilMaskSeparate(Face, name(v[3]));
    glStencilOpSeparate(Face, enumerant(v[4]), enumerant(v[5]), enumerant(v[6]));
}

// Reads to client memory (the rare count of lost fragments, pictures).
constexpr GLenum kPack[] = {GL_PACK_ALIGNMENT,    GL_PACK_ROW_LENGTH,  GL_PACK_SKIP_PIXELS, GL_PACK_SKIP_ROWS,
                            GL_PACK_IMAGE_HEIGHT, GL_PACK_SKIP_IMAGES, GL_PACK_SWAP_BYTES};
constexpr GLint kPackDefaults[] = {4, 0, 0, 0, 0, 0, GL_FALSE};

// The table. An item a stage depends on and sets itself has no reset; one
// it depends on without setting it is reset to GL's initial value. Not
// here, as no stage changes or depends on them: the bindings of buffer
// targets, renderbuffers and program pipelines the library never binds;
// unpack state (buffer and texture clears read their one value from client
// memory, whatever it says); values that act only under a capability the
// stages keep off (blend colour and equations, logic op, coverage value,
// front face and cull mode), or on what the library never draws or samples
// (line width, point size, patch size, cube maps); the provoking vertex (a
// triangle's vertices carry the same flat values), hints, and the clear
// values (clears go through glClearNamedFramebuffer*).
constexpr StateItem kState[] = {
    // A program deleted while current lives until it is unbound, which the
    // stages did: GL would give none back either.
    {"program", [] { return integers(GL_CURRENT_PROGRAM); },
     [](const Values& v) { glUseProgram(v[0] != 0 && glIsProgram(name(v[0])) ? name(v[0]) : 0); }, nullptr},
    {"vertex array", [] { return integers(GL_VERTEX_ARRAY_BINDING); },
     [](const Values& v) { glBindVertexArray(name(v[0])); }, nullptr},
    {"draw framebuffer", [] { return integers(GL_DRAW_FRAMEBUFFER_BINDING); },
     [](const Values& v) { glBindFramebuffer(GL_DRAW_FRAMEBUFFER, name(v[0])); }, nullptr},
    {"read framebuffer", [] { return integers(GL_READ_FRAMEBUFFER_BINDING); },
     [](const Values& v) { glBindFramebuffer(GL_READ_FRAMEBUFFER, name(v[0])); }, nullptr},
    // Buffer, start and size of each binding point the shaders declare
    // (size 0: bound whole); an indexed bind also sets the generic point,
    // which comes after.
    {"storage buffers",
     [] {
         Values values;
         for (GLuint i = 0; i < gpu::kBindingCount; ++i)
             for (const GLenum n :
                  {GL_SHADER_STORAGE_BUFFER_BINDING, GL_SHADER_STORAGE_BUFFER_START, GL_SHADER_STORAGE_BUFFER_SIZE})
                 push(values, n, i);
         return values;
     },
     [](const Values& v) {
         for (GLuint i = 0; i < gpu::kBindingCount; ++i)
             bind_range(GL_SHADER_STORAGE_BUFFER, i, v[3 * i], v[3 * i + 1], v[3 * i + 2]);
     },
     nullptr},
    {"storage buffer", [] { return integers(GL_SHADER_STORAGE_BUFFER_BINDING); },
     [](const Values& v) { glBindBuffer(GL_SHADER_STORAGE_BUFFER, name(v[0])); }, nullptr},
    // The feedback reduction binds its buffer to the default transform
    // feedback object (its reset below), so that the caller's object is
    // never written to: the default object's binding and the generic point,
    // read and written with that object bound, before the object binding.
    {"default transform feedback buffers",
     [] {
         const GLint bound = get(GL_TRANSFORM_FEEDBACK_BINDING);
         glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
         Values values = integers(GL_TRANSFORM_FEEDBACK_BUFFER_BINDING);
         for (const GLenum n : {GL_TRANSFORM_FEEDBACK_BUFFER_BINDING, GL_TRANSFORM_FEEDBACK_BUFFER_START,
                                GL_TRANSFORM_FEEDBACK_BUFFER_SIZE})
             push(values, n, gpu::kFeedbackBuffer);
         glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, static_cast<GLuint>(bound));
         return values;
     },
     [](const Values& v) {
         glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
         bind_range(GL_TRANSFORM_FEEDBACK_BUFFER, gpu::kFeedbackBuffer, v[1], v[2], v[3]);
         glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, name(v[0]));
     },
     nullptr},
    {"transform feedback", [] { return integers(GL_TRANSFORM_FEEDBACK_BINDING); },
     [](const Values& v) { glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, name(v[0])); },
     [] { glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0); }},
    // Timer and feedback counts are read to client memory.
    {"query buffer", [] { return integers(GL_QUERY_BUFFER_BINDING); },
     [](const Values& v) { glBindBuffer(GL_QUERY_BUFFER, name(v[0])); }, [] { glBindBuffer(GL_QUERY_BUFFER, 0); }},
    {"pixel pack buffer", [] { return integers(GL_PIXEL_PACK_BUFFER_BINDING); },
     [](const Values& v) { glBindBuffer(GL_PIXEL_PACK_BUFFER, name(v[0])); },
     [] { glBindBuffer(GL_PIXEL_PACK_BUFFER, 0); }},
    {"image unit",
     [] {
         Values values;
         for (const GLenum n : {GL_IMAGE_BINDING_NAME, GL_IMAGE_BINDING_LEVEL, GL_IMAGE_BINDING_LAYERED,
                                GL_IMAGE_BINDING_LAYER, GL_IMAGE_BINDING_ACCESS, GL_IMAGE_BINDING_FORMAT})
             push(values, n, gpu::kImageCounts);
         return values;
     },
     [](const Values& v) {
         glBindImageTexture(gpu::kImageCounts, name(v[0]), integer(v[1]), v[2] != 0, integer(v[3]), enumerant(v[4]),
                            enumerant(v[5]));
     },
     nullptr},
    // Per target: glBindTextureUnit would clear a unit's other targets.
    {"textures",
     [] {
         return per_unit([](Values& values) {
             for (const GLenum binding : kTextureBindings) values.push_back(integers(binding)[0]);
         });
     },
     [](const Values& v) {
         for (GLuint u = 0, i = 0; u < gpu::kTextureUnitCount; ++u) {
             glActiveTexture(GL_TEXTURE0 + u);
             for (const GLenum target : kTextureTargets) glBindTexture(target, name(v[i++]));
         }
     },
     nullptr},
    // A sampler object overrides a texture's own parameters: the integer
    // counts texture would be incomplete under a linear one.
    {"samplers", [] { return per_unit([](Values& values) { values.push_back(integers(GL_SAMPLER_BINDING)[0]); }); },
     [](const Values& v) {
         for (GLuint u = 0; u < gpu::kTextureUnitCount; ++u) glBindSampler(u, name(v[u]));
     },
     [] {
         for (GLuint u = 0; u < gpu::kTextureUnitCount; ++u) glBindSampler(u, 0);
     }},
    {"active texture", [] { return integers(GL_ACTIVE_TEXTURE); },
     [](const Values& v) { glActiveTexture(enumerant(v[0])); }, nullptr},

    // Every capability of GL 4.5 core but the debug output's (the caller's
    // to set): some act on what they do not name, so none is left to
    // chance. Mesa's llvmpipe draws a multisample picture's triangles
    // differently with line smoothing, or with line and point offsets, on.
    // Discard also drops clears, and the A-buffer's clear comes first.
    capability<GL_RASTERIZER_DISCARD, Reset::Off>("rasterizer discard"),
    capability<GL_MULTISAMPLE, Reset::ByStages>("multisample"),
    capability<GL_DEPTH_TEST, Reset::ByStages>("depth test"),
    capability<GL_CULL_FACE, Reset::ByStages>("cull face"),
    capability<GL_STENCIL_TEST, Reset::Off>("stencil test"),
    capability<GL_SAMPLE_MASK, Reset::Off>("sample mask"),
    // A logic op applies to the integer A-buffer layers.
    capability<GL_COLOR_LOGIC_OP, Reset::Off>("logic op"),
    // Stencil routing needs each fragment to reach every sample the mask
    // lets through, with its coverage unchanged.
    capability<GL_SAMPLE_SHADING, Reset::Off>("sample shading"),
    capability<GL_SAMPLE_ALPHA_TO_COVERAGE, Reset::Off>("alpha to coverage"),
    capability<GL_SAMPLE_ALPHA_TO_ONE, Reset::Off>("alpha to one"),
    capability<GL_SAMPLE_COVERAGE, Reset::Off>("sample coverage"),
    // A smoothed polygon may give fragments to pixels its edges only touch.
    capability<GL_POLYGON_SMOOTH, Reset::Off>("polygon smooth"),
    capability<GL_LINE_SMOOTH, Reset::Off>("line smooth"),
    capability<GL_POLYGON_OFFSET_FILL, Reset::ByStages>("polygon offset fill"),
    capability<GL_POLYGON_OFFSET_LINE, Reset::Off>("polygon offset line"),
    capability<GL_POLYGON_OFFSET_POINT, Reset::Off>("polygon offset point"),
    // Pictures: clipped at the near and far planes, and dithered or not as
    // GL's default has it (tests compare their pixels).
    capability<GL_DEPTH_CLAMP, Reset::Off>("depth clamp"),
    capability<GL_DITHER, Reset::On>("dither"),
    capability<GL_FRAMEBUFFER_SRGB, Reset::Off>("framebuffer sRGB"),
    capability<GL_PRIMITIVE_RESTART, Reset::Off>("primitive restart"),
    capability<GL_PRIMITIVE_RESTART_FIXED_INDEX, Reset::Off>("primitive restart fixed index"),
    capability<GL_PROGRAM_POINT_SIZE, Reset::Off>("program point size"),
    capability<GL_TEXTURE_CUBE_MAP_SEAMLESS, Reset::Off>("cube map seamless"),
    // No shader writes gl_ClipDistance: an enabled plane is undefined.
    {"clip distances",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_CLIP_DISTANCES); ++i) values.push_back(glIsEnabled(GL_CLIP_DISTANCE0 + i));
         return values;
     },
     [](const Values& v) {
         for (GLuint i = 0; i < v.size(); ++i) set_enabled(GL_CLIP_DISTANCE0 + i, v[i] != 0);
     },
     [] {
         for (GLuint i = 0; i < count(GL_MAX_CLIP_DISTANCES); ++i) glDisable(GL_CLIP_DISTANCE0 + i);
     }},
    // Clears are scissored; glDisable and glEnable set every viewport's.
    {"scissor tests",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_VIEWPORTS); ++i) values.push_back(glIsEnabledi(GL_SCISSOR_TEST, i));
         return values;
     },
     [](const Values& v) {
         for (GLuint i = 0; i < v.size(); ++i) set_enabled(GL_SCISSOR_TEST, i, v[i] != 0);
     },
     [] { glDisable(GL_SCISSOR_TEST); }},
    {"blends",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_DRAW_BUFFERS); ++i) values.push_back(glIsEnabledi(GL_BLEND, i));
         return values;
     },
     [](const Values& v) {
         for (GLuint i = 0; i < v.size(); ++i) set_enabled(GL_BLEND, i, v[i] != 0);
     },
     nullptr},
    // glViewport and glScissor set every viewport's: all of them saved.
    {"viewports",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_VIEWPORTS); ++i) {
             GLfloat box[4] = {};
             glGetFloati_v(GL_VIEWPORT, i, box);
             values.insert(values.end(), box, box + 4);
         }
         return values;
     },
     [](const Values& v) {
         const std::vector<GLfloat> boxes(v.begin(), v.end());
         glViewportArrayv(0, static_cast<GLsizei>(boxes.size() / 4), boxes.data());
     },
     nullptr},
    {"scissor boxes",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_VIEWPORTS); ++i) {
             GLint box[4] = {};
             glGetIntegeri_v(GL_SCISSOR_BOX, i, box);
             values.insert(values.end(), box, box + 4);
         }
         return values;
     },
     [](const Values& v) {
         const std::vector<GLint> boxes(v.begin(), v.end());
         glScissorArrayv(0, static_cast<GLsizei>(boxes.size() / 4), boxes.data());
     },
     nullptr},
    // Pictures' depth test compares window depths.
    {"depth ranges",
     [] {
         Values values;
         for (GLuint i = 0; i < count(GL_MAX_VIEWPORTS); ++i) {
             GLdouble range[2] = {};
             glGetDoublei_v(GL_DEPTH_RANGE, i, range);
             values.insert(values.end(), range, range + 2);
         }
         return values;
     },
     [](const Values& v) { glDepthRangeArrayv(0, static_cast<GLsizei>(v.size() / 2), v.data()); },
     [] { glDepthRange(0.0, 1.0); }},
    {"stencil front", stencil<kStencilFront>, set_stencil<GL_FRONT>, nullptr},
    {"stencil back", stencil<kStencilBack>, set_stencil<GL_BACK>, nullptr},
    // Clears are masked; the library draws to colour buffer 0 only.
    {"colour mask",
     [] {
         GLboolean mask[4] = {};
         glGetBooleani_v(GL_COLOR_WRITEMASK, 0, mask);
         return Values(mask, mask + 4);
     },
     [](const Values& v) { glColorMaski(0, v[0] != 0, v[1] != 0, v[2] != 0, v[3] != 0); },
     [] { glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE); }},
    {"sample mask word",
     [] {
         Values values;
         push(values, GL_SAMPLE_MASK_VALUE, 0);
         return values;
     },
     [](const Values& v) { glSampleMaski(0, name(v[0])); }, nullptr},
    // Core profile: one mode for both faces (the query gives it twice).
    {"polygon mode", [] { return integers(GL_POLYGON_MODE, 2); },
     [](const Values& v) { glPolygonMode(GL_FRONT_AND_BACK, enumerant(v[0])); },
     [] { glPolygonMode(GL_FRONT_AND_BACK, GL_FILL); }},
    // The origin decides which way up the A-buffer's rows run.
    {"clip control",
     [] {
         return Values{integers(GL_CLIP_ORIGIN)[0], integers(GL_CLIP_DEPTH_MODE)[0]};
     },
     [](const Values& v) { glClipControl(enumerant(v[0]), enumerant(v[1])); },
     [] { glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE); }},
    {"depth func", [] { return integers(GL_DEPTH_FUNC); }, [](const Values& v) { glDepthFunc(enumerant(v[0])); },
     nullptr},
    {"depth mask", [] { return integers(GL_DEPTH_WRITEMASK); }, [](const Values& v) { glDepthMask(v[0] != 0); },
     nullptr},
    {"polygon offset",
     [] {
         GLfloat factor = 0.0f, units = 0.0f;
         glGetFloatv(GL_POLYGON_OFFSET_FACTOR, &factor);
         glGetFloatv(GL_POLYGON_OFFSET_UNITS, &units);
         return Values{factor, units};
     },
     [](const Values& v) { glPolygonOffset(static_cast<GLfloat>(v[0]), static_cast<GLfloat>(v[1])); }, nullptr},
    {"pixel pack",
     [] {
         Values values;
         for (const GLenum n : kPack) values.push_back(integers(n)[0]);
         return values;
     },
     [](const Values& v) {
         for (std::size_t i = 0; i < std::size(kPack); ++i) glPixelStorei(kPack[i], integer(v[i]));
     },
     [] {
         for (std::size_t i = 0; i < std::size(kPack); ++i) glPixelStorei(kPack[i], kPackDefaults[i]);
     }},
};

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
    const GLint streams = get(GL_MAX_VERTEX_STREAMS);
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
            if (get(GL_DEBUG_GROUP_STACK_DEPTH) <= 1) {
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

std::span<const StateItem> state_items() { return kState; }

void set_stage_defaults()
{
    for (const StateItem& item : kState)
        if (item.reset != nullptr) item.reset();
}

CallerStateGuard::CallerStateGuard(const ContextBinding& context) : adopted_(context.adopted())
{
    if (!adopted_) return;
    caller_errors_ = take_errors();
    if (const std::string activity = caller_activity(); !activity.empty()) {
        give_back(caller_errors_);
        throw Error("the caller's GL context is busy: " + activity +
                    "; end it (or pause transform feedback) before calling abcd, whose draws it would count or "
                    "capture");
    }
    saved_.reserve(std::size(kState));
    for (const StateItem& item : kState) saved_.push_back(item.read());
}

CallerStateGuard::~CallerStateGuard()
{
    if (!adopted_) return;
    for (std::size_t i = 0; i < std::size(kState); ++i) kState[i].write(saved_[i]);
    // The library's own errors were raised and taken by check_errors; any
    // left are its to clear, not the caller's to find.
    take_errors();
    give_back(caller_errors_);
}

}  // namespace abcd::detail
