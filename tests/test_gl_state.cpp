// A caller's context (adopted) keeps its GL state across every public call
// that issues GL, and that state does not change what a query finds.
#include <catch2/catch.hpp>

#include <epoxy/gl.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/world.hpp"
#include "gl/gl.hpp"
#include "gl_fixture.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

// Every field read back by name, independently of GlStateGuard: the ones it
// covers and some it leaves alone (to catch a stage that starts changing them).
using State = std::map<std::string, std::vector<std::int64_t>>;

void put(State& state, const std::string& name, GLenum pname, int count = 1)
{
    std::vector<GLint64> values(16, 0);
    glGetInteger64v(pname, values.data());
    state[name].assign(values.begin(), values.begin() + count);
}

void put_indexed(State& state, const std::string& name, GLenum pname, GLuint index, int count = 1)
{
    std::vector<GLint64> values(16, 0);
    glGetInteger64i_v(pname, index, values.data());
    state[name + "[" + std::to_string(index) + "]"].assign(values.begin(), values.begin() + count);
}

void put_enabled(State& state, const std::string& name, GLenum capability) { state[name] = {glIsEnabled(capability)}; }

void put_enabled(State& state, const std::string& name, GLenum capability, GLuint index)
{
    state[name + "[" + std::to_string(index) + "]"] = {glIsEnabledi(capability, index)};
}

void put_bools(State& state, const std::string& name, GLenum pname, GLuint index)
{
    GLboolean values[4] = {};
    glGetBooleani_v(pname, index, values);
    state[name + "[" + std::to_string(index) + "]"] = {values[0], values[1], values[2], values[3]};
}

State snapshot()
{
    State s;
    put(s, "program", GL_CURRENT_PROGRAM);
    put(s, "vertex array", GL_VERTEX_ARRAY_BINDING);
    put(s, "draw framebuffer", GL_DRAW_FRAMEBUFFER_BINDING);
    put(s, "read framebuffer", GL_READ_FRAMEBUFFER_BINDING);
    put(s, "transform feedback", GL_TRANSFORM_FEEDBACK_BINDING);
    put(s, "storage buffer", GL_SHADER_STORAGE_BUFFER_BINDING);
    for (GLuint i = 0; i < 24; ++i) {
        put_indexed(s, "storage buffer", GL_SHADER_STORAGE_BUFFER_BINDING, i);
        put_indexed(s, "storage start", GL_SHADER_STORAGE_BUFFER_START, i);
        put_indexed(s, "storage size", GL_SHADER_STORAGE_BUFFER_SIZE, i);
    }
    for (GLuint i = 0; i < 4; ++i) {
        put_indexed(s, "uniform buffer", GL_UNIFORM_BUFFER_BINDING, i);
        put_indexed(s, "atomic counter buffer", GL_ATOMIC_COUNTER_BUFFER_BINDING, i);
    }
    // Feedback buffers of the caller's object, then of the default one.
    for (const GLint object : {-1, 0}) {
        GLint bound = 0;
        glGetIntegerv(GL_TRANSFORM_FEEDBACK_BINDING, &bound);
        if (object == 0) glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
        const std::string prefix = object == 0 ? "default " : "";
        put(s, prefix + "feedback buffer", GL_TRANSFORM_FEEDBACK_BUFFER_BINDING);
        for (GLuint i = 0; i < 2; ++i) {
            put_indexed(s, prefix + "feedback buffer", GL_TRANSFORM_FEEDBACK_BUFFER_BINDING, i);
            put_indexed(s, prefix + "feedback start", GL_TRANSFORM_FEEDBACK_BUFFER_START, i);
            put_indexed(s, prefix + "feedback size", GL_TRANSFORM_FEEDBACK_BUFFER_SIZE, i);
        }
        glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, static_cast<GLuint>(bound));
    }
    put(s, "array buffer", GL_ARRAY_BUFFER_BINDING);
    put(s, "element buffer", GL_ELEMENT_ARRAY_BUFFER_BINDING);
    put(s, "query buffer", GL_QUERY_BUFFER_BINDING);
    put(s, "pixel pack buffer", GL_PIXEL_PACK_BUFFER_BINDING);
    put(s, "pixel unpack buffer", GL_PIXEL_UNPACK_BUFFER_BINDING);
    put(s, "dispatch indirect buffer", GL_DISPATCH_INDIRECT_BUFFER_BINDING);
    put(s, "draw indirect buffer", GL_DRAW_INDIRECT_BUFFER_BINDING);
    put(s, "copy read buffer", GL_COPY_READ_BUFFER_BINDING);
    put(s, "copy write buffer", GL_COPY_WRITE_BUFFER_BINDING);
    put(s, "uniform buffer", GL_UNIFORM_BUFFER_BINDING);
    put(s, "atomic counter buffer", GL_ATOMIC_COUNTER_BUFFER_BINDING);
    put(s, "renderbuffer", GL_RENDERBUFFER_BINDING);
    put(s, "program pipeline", GL_PROGRAM_PIPELINE_BINDING);
    for (GLuint u = 0; u < 2; ++u) {
        put_indexed(s, "image texture", GL_IMAGE_BINDING_NAME, u);
        put_indexed(s, "image level", GL_IMAGE_BINDING_LEVEL, u);
        put_indexed(s, "image layered", GL_IMAGE_BINDING_LAYERED, u);
        put_indexed(s, "image layer", GL_IMAGE_BINDING_LAYER, u);
        put_indexed(s, "image access", GL_IMAGE_BINDING_ACCESS, u);
        put_indexed(s, "image format", GL_IMAGE_BINDING_FORMAT, u);
    }
    GLint active = 0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    s["active texture"] = {active};
    for (GLuint u = 0; u < 3; ++u) {
        glActiveTexture(GL_TEXTURE0 + u);
        const std::string unit = " unit " + std::to_string(u);
        put(s, "texture 2D" + unit, GL_TEXTURE_BINDING_2D);
        put(s, "texture 2D multisample" + unit, GL_TEXTURE_BINDING_2D_MULTISAMPLE);
        put(s, "texture 2D multisample array" + unit, GL_TEXTURE_BINDING_2D_MULTISAMPLE_ARRAY);
        put(s, "texture 3D" + unit, GL_TEXTURE_BINDING_3D);
        put(s, "texture 2D array" + unit, GL_TEXTURE_BINDING_2D_ARRAY);
        put(s, "sampler" + unit, GL_SAMPLER_BINDING);
    }
    glActiveTexture(static_cast<GLenum>(active));

    for (const auto& [name, capability] : std::map<std::string, GLenum>{
             {"multisample", GL_MULTISAMPLE},
             {"sample mask", GL_SAMPLE_MASK},
             {"stencil test", GL_STENCIL_TEST},
             {"depth test", GL_DEPTH_TEST},
             {"cull face", GL_CULL_FACE},
             {"rasterizer discard", GL_RASTERIZER_DISCARD},
             {"logic op", GL_COLOR_LOGIC_OP},
             {"sample shading", GL_SAMPLE_SHADING},
             {"alpha to coverage", GL_SAMPLE_ALPHA_TO_COVERAGE},
             {"sample coverage", GL_SAMPLE_COVERAGE},
             {"dither", GL_DITHER},
             {"primitive restart", GL_PRIMITIVE_RESTART},
             {"polygon offset fill", GL_POLYGON_OFFSET_FILL},
             {"program point size", GL_PROGRAM_POINT_SIZE},
             {"framebuffer sRGB", GL_FRAMEBUFFER_SRGB},
             {"depth clamp", GL_DEPTH_CLAMP},
         })
        put_enabled(s, name, capability);
    GLint viewports = 0, draw_buffers = 0;
    glGetIntegerv(GL_MAX_VIEWPORTS, &viewports);
    glGetIntegerv(GL_MAX_DRAW_BUFFERS, &draw_buffers);
    for (GLuint v = 0; v < static_cast<GLuint>(viewports); ++v) {
        GLfloat box[4] = {};
        glGetFloati_v(GL_VIEWPORT, v, box);
        s["viewport[" + std::to_string(v) + "]"] = {std::int64_t(box[0]), std::int64_t(box[1]), std::int64_t(box[2]),
                                                    std::int64_t(box[3])};
        put_indexed(s, "scissor box", GL_SCISSOR_BOX, v, 4);
        put_enabled(s, "scissor test", GL_SCISSOR_TEST, v);
    }
    for (GLuint b = 0; b < static_cast<GLuint>(draw_buffers); ++b) {
        put_enabled(s, "blend", GL_BLEND, b);
        put_bools(s, "colour mask", GL_COLOR_WRITEMASK, b);
    }
    for (const auto& [name, pname] : std::map<std::string, GLenum>{
             {"stencil func", GL_STENCIL_FUNC},
             {"stencil ref", GL_STENCIL_REF},
             {"stencil value mask", GL_STENCIL_VALUE_MASK},
             {"stencil writemask", GL_STENCIL_WRITEMASK},
             {"stencil fail", GL_STENCIL_FAIL},
             {"stencil depth fail", GL_STENCIL_PASS_DEPTH_FAIL},
             {"stencil depth pass", GL_STENCIL_PASS_DEPTH_PASS},
             {"stencil back func", GL_STENCIL_BACK_FUNC},
             {"stencil back ref", GL_STENCIL_BACK_REF},
             {"stencil back value mask", GL_STENCIL_BACK_VALUE_MASK},
             {"stencil back writemask", GL_STENCIL_BACK_WRITEMASK},
             {"stencil back fail", GL_STENCIL_BACK_FAIL},
             {"stencil back depth fail", GL_STENCIL_BACK_PASS_DEPTH_FAIL},
             {"stencil back depth pass", GL_STENCIL_BACK_PASS_DEPTH_PASS},
             {"stencil clear value", GL_STENCIL_CLEAR_VALUE},
             {"depth func", GL_DEPTH_FUNC},
             {"depth writemask", GL_DEPTH_WRITEMASK},
             {"blend source", GL_BLEND_SRC_RGB},
             {"blend equation", GL_BLEND_EQUATION_RGB},
             {"clip origin", GL_CLIP_ORIGIN},
             {"clip depth mode", GL_CLIP_DEPTH_MODE},
             {"provoking vertex", GL_PROVOKING_VERTEX},
             {"patch vertices", GL_PATCH_VERTICES},
             {"pack alignment", GL_PACK_ALIGNMENT},
             {"pack row length", GL_PACK_ROW_LENGTH},
             {"unpack alignment", GL_UNPACK_ALIGNMENT},
             {"unpack row length", GL_UNPACK_ROW_LENGTH},
         })
        put(s, name, pname);
    put(s, "polygon mode", GL_POLYGON_MODE, 2);
    put_indexed(s, "sample mask value", GL_SAMPLE_MASK_VALUE, 0);
    GLfloat clear[4] = {};
    glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
    s["clear colour (x1000)"] = {std::int64_t(clear[0] * 1000), std::int64_t(clear[1] * 1000),
                                 std::int64_t(clear[2] * 1000), std::int64_t(clear[3] * 1000)};
    return s;
}

std::vector<std::string> changed(const State& before, const State& after)
{
    std::vector<std::string> names;
    for (const auto& [name, values] : before)
        if (after.at(name) != values) names.push_back(name);
    return names;
}

// The caller's objects, bound everywhere the library binds its own.
struct CallerState {
    std::vector<detail::Buffer> buffers;
    detail::Texture plain, multisample, multisample_array, volume;
    detail::Framebuffer draw, read;
    detail::VertexArray vertex_array;
    GLuint program = 0, feedback = 0, sampler = 0;

    CallerState()
    {
        for (int i = 0; i < 6; ++i) {
            buffers.push_back(detail::make_buffer("caller buffer"));
            glNamedBufferStorage(buffers.back().id(), 4096, nullptr, GL_DYNAMIC_STORAGE_BIT);
        }
        plain = detail::make_texture(GL_TEXTURE_2D, "caller 2D");
        glTextureStorage2D(plain.id(), 1, GL_RGBA8, 4, 4);
        multisample = detail::make_texture(GL_TEXTURE_2D_MULTISAMPLE, "caller 2D multisample");
        multisample_array = detail::make_texture(GL_TEXTURE_2D_MULTISAMPLE_ARRAY, "caller 2D multisample array");
        volume = detail::make_texture(GL_TEXTURE_3D, "caller 3D");
        draw = detail::make_framebuffer("caller draw");
        read = detail::make_framebuffer("caller read");
        vertex_array = detail::make_vertex_array("caller vertex array");
        const char* source = "#version 450 core\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
        program = glCreateShaderProgramv(GL_COMPUTE_SHADER, 1, &source);
        glCreateTransformFeedbacks(1, &feedback);
        glCreateSamplers(1, &sampler);
        glSamplerParameteri(sampler, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glSamplerParameteri(sampler, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    ~CallerState()
    {
        glDeleteProgram(program);
        glDeleteTransformFeedbacks(1, &feedback);
        glDeleteSamplers(1, &sampler);
    }

    GLuint buffer(int i) const { return buffers[static_cast<std::size_t>(i)].id(); }

    // Every field away from its default (and from what a stage would set).
    void bind() const
    {
        glUseProgram(program);
        glBindVertexArray(vertex_array.id());
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer(5));
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, draw.id());
        glBindFramebuffer(GL_READ_FRAMEBUFFER, read.id());
        for (GLuint i = 0; i < 20; ++i) {
            if (i % 3 == 0) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, i, buffer(i % 6));
            if (i % 3 == 1) glBindBufferRange(GL_SHADER_STORAGE_BUFFER, i, buffer(i % 6), 256 * (i % 4), 512);
        }
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer(2));
        glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer(1), 64, 128);  // the default object's
        glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, feedback);
        glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffer(3), 32, 256);
        glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 1, buffer(4));
        glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffer(0));
        glBindBuffer(GL_ARRAY_BUFFER, buffer(0));
        glBindBuffer(GL_QUERY_BUFFER, buffer(1));
        glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer(2));
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, buffer(3));
        glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, buffer(4));
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, buffer(5));
        glBindBufferBase(GL_UNIFORM_BUFFER, 1, buffer(1));
        glBindBufferBase(GL_ATOMIC_COUNTER_BUFFER, 2, buffer(2));
        glBindImageTexture(0, plain.id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_RGBA8);
        glBindImageTexture(1, plain.id(), 0, GL_TRUE, 0, GL_WRITE_ONLY, GL_RGBA8UI);
        for (GLuint u = 0; u < 3; ++u) {
            glActiveTexture(GL_TEXTURE0 + u);
            glBindTexture(GL_TEXTURE_2D, plain.id());
            glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, multisample.id());
            glBindTexture(GL_TEXTURE_2D_MULTISAMPLE_ARRAY, multisample_array.id());
            glBindTexture(GL_TEXTURE_3D, volume.id());
            glBindSampler(u, sampler);
        }
        glActiveTexture(GL_TEXTURE5);

        glDisable(GL_MULTISAMPLE);
        for (const GLenum capability :
             {GL_SAMPLE_MASK, GL_STENCIL_TEST, GL_DEPTH_TEST, GL_CULL_FACE, GL_RASTERIZER_DISCARD, GL_COLOR_LOGIC_OP,
              GL_SAMPLE_SHADING, GL_SAMPLE_ALPHA_TO_COVERAGE, GL_SAMPLE_COVERAGE, GL_PRIMITIVE_RESTART,
              GL_POLYGON_OFFSET_FILL, GL_PROGRAM_POINT_SIZE, GL_DEPTH_CLAMP})
            glEnable(capability);
        glDisable(GL_DITHER);
        GLint viewports = 0, draw_buffers = 0;
        glGetIntegerv(GL_MAX_VIEWPORTS, &viewports);
        glGetIntegerv(GL_MAX_DRAW_BUFFERS, &draw_buffers);
        for (GLuint v = 0; v < static_cast<GLuint>(viewports); ++v) {
            glViewportIndexedf(v, 3.0f + v, 5.0f + v, 101.0f + v, 67.0f + v);
            glScissorIndexed(v, 7 + v, 11 + v, 13 + v, 17 + v);
            if (v % 2 == 0) glEnablei(GL_SCISSOR_TEST, v);
        }
        for (GLuint b = 0; b < static_cast<GLuint>(draw_buffers); ++b) {
            if (b % 3 == 0) glEnablei(GL_BLEND, b);
            glColorMaski(b, b % 2 == 0, GL_FALSE, GL_TRUE, b % 2 == 1);
        }
        glStencilFuncSeparate(GL_FRONT, GL_LESS, 7, 0x3C);
        glStencilFuncSeparate(GL_BACK, GL_GEQUAL, 3, 0xF0);
        glStencilOpSeparate(GL_FRONT, GL_INCR, GL_INVERT, GL_ZERO);
        glStencilOpSeparate(GL_BACK, GL_KEEP, GL_DECR_WRAP, GL_INCR_WRAP);
        glStencilMaskSeparate(GL_FRONT, 0x5A);
        glStencilMaskSeparate(GL_BACK, 0xA5);
        glClearStencil(9);
        glDepthFunc(GL_GREATER);
        glDepthMask(GL_FALSE);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glBlendEquation(GL_MAX);
        glSampleMaski(0, 0x5);
        glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        glClipControl(GL_UPPER_LEFT, GL_ZERO_TO_ONE);
        glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
        glPatchParameteri(GL_PATCH_VERTICES, 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 8);
        glPixelStorei(GL_PACK_ROW_LENGTH, 3);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 5);
        glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
    }
};

const Mesh& bunny()
{
    static const Mesh mesh = load_mesh(std::string(ABCD_DATA_DIR) + "/bunny.obj");
    return mesh;
}

Pose moved()
{
    Pose pose(1.0);
    pose[3][0] = 0.3;
    return pose;
}

struct Pipeline {
    const char* name;
    Options options;
};

std::vector<Pipeline> pipelines()
{
    std::vector<Pipeline> all;
    for (const ABufferKind abuffer : {ABufferKind::Lists, ABufferKind::Stencil})
        for (const Reduction reduction : {Reduction::Compute, Reduction::TransformFeedback}) {
            Options options;
            options.abuffer = abuffer;
            options.reduction = reduction;
            all.push_back({abuffer == ABufferKind::Lists
                               ? (reduction == Reduction::Compute ? "lists + compute" : "lists + feedback")
                               : (reduction == Reduction::Compute ? "stencil + compute" : "stencil + feedback"),
                           options});
        }
    return all;
}

// What the queries find on the shared context in its default state.
struct Found {
    std::vector<TrianglePair> pair, self;
    std::vector<ObjectResult> world;
};

Found run_queries(const Context& context, const Options& options, const CallerState* caller)
{
    Found found;
    const auto after_call = [&](const char* call, const State& before) {
        if (caller == nullptr) return;
        INFO(call << " changed the caller's state");
        CHECK(changed(before, snapshot()) == std::vector<std::string>{});
    };
    State before = snapshot();
    Detector detector(context);
    after_call("Detector::Detector", before);
    found.pair = detector.collide(bunny(), Pose(1.0), bunny(), moved(), options).pairs;
    after_call("Detector::collide", before);
    found.self = detector.collide_self(bunny(), Pose(1.0), options).pairs;
    after_call("Detector::collide_self", before);
    World world(context);
    after_call("World::World", before);
    world.add(bunny(), Pose(1.0), true);
    world.add(bunny(), moved());
    found.world = world.collide(options).collisions;
    after_call("World::collide", before);
    return found;
}

}  // namespace

TEST_CASE("queries on an adopted context leave every piece of its GL state as found", "[gl-state]")
{
    for (const Pipeline& pipeline : pipelines()) {
        INFO("pipeline: " << pipeline.name);
        test::context().make_current();
        const Found clean = run_queries(test::context(), pipeline.options, nullptr);
        REQUIRE(!clean.pair.empty());
        REQUIRE(!clean.world.empty());
        {
            // The caller's own context, wrapped as a simulation would.
            const Context own = Context::create();
            const Context adopted = Context::adopt_current();
            const CallerState caller;
            caller.bind();
            REQUIRE(glGetError() == GL_NO_ERROR);
            const State before = snapshot();
            const Found found = run_queries(adopted, pipeline.options, &caller);
            CHECK(changed(before, snapshot()) == std::vector<std::string>{});
            // The caller's state changed nothing either.
            CHECK(found.pair == clean.pair);
            CHECK(found.self == clean.self);
            REQUIRE(found.world.size() == clean.world.size());
            for (std::size_t i = 0; i < found.world.size(); ++i)
                CHECK(found.world[i].result.pairs == clean.world[i].result.pairs);
        }
        test::context().make_current();
    }
}

TEST_CASE("a caller's program deleted while current does not make a query fail", "[gl-state]")
{
    // Legal GL: a program deleted while in use lives until it is unbound.
    // A query unbinds it, so it is gone by the time the caller's state is
    // given back, and binding its name again would be GL_INVALID_VALUE.
    test::context().make_current();
    const Found clean = run_queries(test::context(), test::options(), nullptr);
    {
        const detail::Program program = detail::link_program("test program", {"list_offsets.comp"});
        glUseProgram(program.id());
    }  // deleted here, still current
    REQUIRE(glGetError() == GL_NO_ERROR);
    Found found;
    REQUIRE_NOTHROW(found = run_queries(test::context(), test::options(), nullptr));
    CHECK(found.pair == clean.pair);
    CHECK(glGetError() == GL_NO_ERROR);
    GLint current = -1;
    glGetIntegerv(GL_CURRENT_PROGRAM, &current);
    CHECK(current == 0);  // what GL itself leaves once the deleted program is unbound
}

TEST_CASE("an error the caller left pending is given back, not blamed on the query", "[gl-state]")
{
    test::context().make_current();
    const Found clean = run_queries(test::context(), test::options(), nullptr);
    REQUIRE(glGetError() == GL_NO_ERROR);
    for (const GLenum error : {GLenum(GL_INVALID_ENUM), GLenum(GL_INVALID_VALUE), GLenum(GL_INVALID_OPERATION)}) {
        INFO("error " << error);
        if (error == GL_INVALID_ENUM) glEnable(GL_NONE);
        if (error == GL_INVALID_VALUE) glLineWidth(-1.0f);
        if (error == GL_INVALID_OPERATION) glEndQuery(GL_SAMPLES_PASSED);
        Found found;
        REQUIRE_NOTHROW(found = run_queries(test::context(), test::options(), nullptr));
        CHECK(found.pair == clean.pair);
        CHECK(glGetError() == error);
        CHECK(glGetError() == GL_NO_ERROR);
    }
}

TEST_CASE("a caller's active query or transform feedback is refused before anything is drawn", "[gl-state]")
{
    test::context().make_current();
    const Mesh box = [] {
        Mesh m;
        m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        return m;
    }();
    Detector detector(test::context());
    const Pose moved = glm::translate(Pose(1.0), glm::dvec3(0.2));
    for (const GLenum target : {GLenum(GL_PRIMITIVES_GENERATED), GLenum(GL_SAMPLES_PASSED), GLenum(GL_TIME_ELAPSED)}) {
        INFO("query " << target);
        GLuint query = 0;
        glCreateQueries(target, 1, &query);
        glBeginQuery(target, query);
        REQUIRE(glGetError() == GL_NO_ERROR);
        CHECK_THROWS_WITH(detector.collide(box, Pose(1.0), box, moved, test::options()),
                          Catch::Contains("query") && Catch::Contains("is active"));
        GLint current = 0;
        glGetQueryiv(target, GL_CURRENT_QUERY, &current);
        CHECK(current == GLint(query));  // still the caller's, still running
        glEndQuery(target);
        CHECK(glGetError() == GL_NO_ERROR);
        glDeleteQueries(1, &query);
        CHECK(!detector.collide(box, Pose(1.0), box, moved, test::options()).pairs.empty());
    }
}
