// A caller's context (adopted) keeps its GL state across every public call
// that issues GL, and that state does not change what a query finds: each
// stage sets what it relies on (lib/src/gl/gl_state.cpp's table).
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
#include "abcd/picture.hpp"
#include "abcd/shapes.hpp"
#include "abcd/volume.hpp"
#include "abcd/world.hpp"
#include "gl/gl.hpp"
#include "gl/gl_state.hpp"
#include "gl/gpu_layout.hpp"
#include "gl_fixture.hpp"
#include "test_options.hpp"

using namespace abcd;

namespace {

// The state table's items (lib/src/gl/gl_state.cpp), read by the table's
// own reads, and beside them state that no stage may change, read by name:
// a stage that starts changing one of these must add it to the table.
using State = std::map<std::string, std::vector<double>>;

State table()
{
    State s;
    for (const detail::StateItem& item : detail::state_items()) s[item.name] = item.read();
    return s;
}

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

void put_enabled(State& state, const std::string& name, GLenum capability)
{
    state[name] = {static_cast<double>(glIsEnabled(capability))};
}

void put_bools(State& state, const std::string& name, GLenum pname, GLuint index)
{
    GLboolean values[4] = {};
    glGetBooleani_v(pname, index, values);
    state[name + "[" + std::to_string(index) + "]"].assign(values, values + 4);
}

GLint limit(GLenum pname)
{
    GLint value = 0;
    glGetIntegerv(pname, &value);
    return value;
}

State snapshot()
{
    State s = table();
    // Binding points, units and buffers past the ones the table names.
    for (GLuint i = detail::gpu::kBindingCount; i < static_cast<GLuint>(limit(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS));
         ++i)
        put_indexed(s, "storage buffer", GL_SHADER_STORAGE_BUFFER_BINDING, i);
    for (GLuint i = 0; i < 4; ++i) {
        put_indexed(s, "uniform buffer", GL_UNIFORM_BUFFER_BINDING, i);
        put_indexed(s, "atomic counter buffer", GL_ATOMIC_COUNTER_BUFFER_BINDING, i);
    }
    // Feedback buffers of the caller's object, and the default one's second.
    put(s, "caller's feedback buffer", GL_TRANSFORM_FEEDBACK_BUFFER_BINDING);
    for (GLuint i = 0; i < 2; ++i) {
        put_indexed(s, "caller's feedback buffer", GL_TRANSFORM_FEEDBACK_BUFFER_BINDING, i);
        put_indexed(s, "caller's feedback start", GL_TRANSFORM_FEEDBACK_BUFFER_START, i);
        put_indexed(s, "caller's feedback size", GL_TRANSFORM_FEEDBACK_BUFFER_SIZE, i);
    }
    GLint bound = 0;
    glGetIntegerv(GL_TRANSFORM_FEEDBACK_BINDING, &bound);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
    put_indexed(s, "default feedback buffer", GL_TRANSFORM_FEEDBACK_BUFFER_BINDING, 1);
    glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, static_cast<GLuint>(bound));
    put(s, "array buffer", GL_ARRAY_BUFFER_BINDING);
    put(s, "element buffer", GL_ELEMENT_ARRAY_BUFFER_BINDING);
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
        if (u == detail::gpu::kImageCounts) continue;
        put_indexed(s, "image texture", GL_IMAGE_BINDING_NAME, u);
        put_indexed(s, "image access", GL_IMAGE_BINDING_ACCESS, u);
        put_indexed(s, "image format", GL_IMAGE_BINDING_FORMAT, u);
    }
    GLint active = 0;
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
    for (GLuint u = 0; u <= detail::gpu::kTextureUnitCount; ++u) {
        glActiveTexture(GL_TEXTURE0 + u);
        const std::string unit = " unit " + std::to_string(u);
        if (u == detail::gpu::kTextureUnitCount) {
            put(s, "texture 2D" + unit, GL_TEXTURE_BINDING_2D);
            put(s, "texture 2D multisample" + unit, GL_TEXTURE_BINDING_2D_MULTISAMPLE);
            put(s, "sampler" + unit, GL_SAMPLER_BINDING);
        }
        put(s, "texture 3D" + unit, GL_TEXTURE_BINDING_3D);
        put(s, "texture 2D array" + unit, GL_TEXTURE_BINDING_2D_ARRAY);
    }
    glActiveTexture(static_cast<GLenum>(active));

    put_enabled(s, "debug output", GL_DEBUG_OUTPUT);
    for (GLuint b = 1; b < static_cast<GLuint>(limit(GL_MAX_DRAW_BUFFERS)); ++b)
        put_bools(s, "colour mask", GL_COLOR_WRITEMASK, b);
    for (const auto& [name, pname] : std::map<std::string, GLenum>{
             {"stencil clear value", GL_STENCIL_CLEAR_VALUE},
             {"blend source", GL_BLEND_SRC_RGB},
             {"blend equation", GL_BLEND_EQUATION_RGB},
             {"provoking vertex", GL_PROVOKING_VERTEX},
             {"patch vertices", GL_PATCH_VERTICES},
             {"unpack alignment", GL_UNPACK_ALIGNMENT},
             {"unpack row length", GL_UNPACK_ROW_LENGTH},
             {"front face", GL_FRONT_FACE},
             {"cull face mode", GL_CULL_FACE_MODE},
             {"logic op mode", GL_LOGIC_OP_MODE},
             {"polygon smooth hint", GL_POLYGON_SMOOTH_HINT},
             {"derivative hint", GL_FRAGMENT_SHADER_DERIVATIVE_HINT},
             {"clamp read colour", GL_CLAMP_READ_COLOR},
         })
        put(s, name, pname);
    for (const auto& [name, pname] : std::map<std::string, GLenum>{
             {"clear colour", GL_COLOR_CLEAR_VALUE},
             {"blend colour", GL_BLEND_COLOR},
             {"point size", GL_POINT_SIZE},
             {"min sample shading", GL_MIN_SAMPLE_SHADING_VALUE},
             {"sample coverage value", GL_SAMPLE_COVERAGE_VALUE},
         }) {
        GLfloat values[4] = {};
        glGetFloatv(pname, values);
        s[name].assign(values, values + 4);
    }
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
        for (const GLenum capability : {GL_SAMPLE_MASK,
                                        GL_STENCIL_TEST,
                                        GL_DEPTH_TEST,
                                        GL_CULL_FACE,
                                        GL_RASTERIZER_DISCARD,
                                        GL_COLOR_LOGIC_OP,
                                        GL_SAMPLE_SHADING,
                                        GL_SAMPLE_ALPHA_TO_COVERAGE,
                                        GL_SAMPLE_COVERAGE,
                                        GL_PRIMITIVE_RESTART,
                                        GL_POLYGON_OFFSET_FILL,
                                        GL_PROGRAM_POINT_SIZE,
                                        GL_DEPTH_CLAMP,
                                        GL_POLYGON_SMOOTH,
                                        GL_LINE_SMOOTH,
                                        GL_SAMPLE_ALPHA_TO_ONE,
                                        GL_POLYGON_OFFSET_LINE,
                                        GL_POLYGON_OFFSET_POINT,
                                        GL_FRAMEBUFFER_SRGB,
                                        GL_PRIMITIVE_RESTART_FIXED_INDEX,
                                        GL_TEXTURE_CUBE_MAP_SEAMLESS})
            glEnable(capability);
        glDisable(GL_DITHER);
        for (GLuint i = 0; i < static_cast<GLuint>(limit(GL_MAX_CLIP_DISTANCES)); i += 2)
            glEnable(GL_CLIP_DISTANCE0 + i);
        const auto viewports = static_cast<GLuint>(limit(GL_MAX_VIEWPORTS));
        const auto draw_buffers = static_cast<GLuint>(limit(GL_MAX_DRAW_BUFFERS));
        for (GLuint v = 0; v < viewports; ++v) {
            glViewportIndexedf(v, 3.0f + v, 5.0f + v, 101.0f + v, 67.0f + v);
            glScissorIndexed(v, 7 + v, 11 + v, 13 + v, 17 + v);
            glDepthRangeIndexed(v, 0.25 + v / 64.0, 0.5);
            if (v % 2 == 0) glEnablei(GL_SCISSOR_TEST, v);
        }
        for (GLuint b = 0; b < draw_buffers; ++b) {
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
        glPolygonOffset(3.0f, 5.0f);
        glClipControl(GL_UPPER_LEFT, GL_ZERO_TO_ONE);
        glProvokingVertex(GL_FIRST_VERTEX_CONVENTION);
        glPatchParameteri(GL_PATCH_VERTICES, 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 8);
        glPixelStorei(GL_PACK_ROW_LENGTH, 3);
        glPixelStorei(GL_PACK_SKIP_PIXELS, 1);
        glPixelStorei(GL_PACK_SKIP_ROWS, 2);
        glPixelStorei(GL_PACK_IMAGE_HEIGHT, 7);
        glPixelStorei(GL_PACK_SKIP_IMAGES, 1);
        glPixelStorei(GL_PACK_SWAP_BYTES, GL_TRUE);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 5);
        glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
        glFrontFace(GL_CW);
        glCullFace(GL_FRONT_AND_BACK);
        glLogicOp(GL_INVERT);
        glHint(GL_POLYGON_SMOOTH_HINT, GL_NICEST);
        glHint(GL_FRAGMENT_SHADER_DERIVATIVE_HINT, GL_FASTEST);
        glClampColor(GL_CLAMP_READ_COLOR, GL_TRUE);
        glBlendColor(0.1f, 0.2f, 0.3f, 0.4f);
        glPointSize(7.0f);
        glMinSampleShading(1.0f);
        glSampleCoverage(0.25f, GL_TRUE);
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

// The other calls that issue GL: the intersection volume and the pictures.
struct Measured {
    std::vector<double> volumes;  // lower, upper, estimate of each
    std::vector<std::vector<std::uint8_t>> pictures;
};

Measured run_volumes_and_pictures(const Context& context, const CallerState* caller)
{
    Measured measured;
    const State before = snapshot();
    const auto after_call = [&](const char* call) {
        if (caller == nullptr) return;
        INFO(call << " changed the caller's state");
        CHECK(changed(before, snapshot()) == std::vector<std::string>{});
    };
    const auto keep = [&](const VolumeResult& v) {
        measured.volumes.insert(measured.volumes.end(), {v.lower, v.upper, v.volume});
    };
    const Mesh sphere = uv_sphere();
    const Pose apart = glm::translate(Pose(1.0), glm::dvec3(0.5, 0.1, 0.0));
    PictureOptions small;
    small.width = 48;
    small.height = 32;
    Detector detector(context);
    keep(detector.intersection_volume(sphere, Pose(1.0), sphere, apart));
    after_call("Detector::intersection_volume");
    const Result result = detector.collide(sphere, Pose(1.0), sphere, apart);
    measured.pictures.push_back(draw(context, sphere, Pose(1.0), sphere, apart, result, small).rgba);
    after_call("abcd::draw");
    World world(context);
    world.add(sphere, Pose(1.0));
    world.add(sphere, apart);
    const Frame frame = world.collide();
    for (const ObjectVolume& v : world.intersection_volumes(frame)) keep(v.result);
    after_call("World::intersection_volumes");
    measured.pictures.push_back(world.draw(frame, small).rgba);
    after_call("World::draw");
    return measured;
}

// A context of the caller's own, made current, wrapped as a simulation would.
struct Adopted {
    Context own = Context::create();
    Context adopted = Context::adopt_current();
};

}  // namespace

TEST_CASE("the caller's state sets every item of the state table away from a new context's", "[gl-state]")
{
    // Else the restore checks below would not see an item left unrestored.
    {
        const Context fresh_context = Context::create();
        const State fresh = table();
        const CallerState caller;
        caller.bind();
        REQUIRE(glGetError() == GL_NO_ERROR);
        const State bound = table();
        std::vector<std::string> unchanged;
        for (const auto& [name, values] : fresh)
            if (bound.at(name) == values) unchanged.push_back(name);
        CHECK(unchanged == std::vector<std::string>{});

        // And the stages' defaults are a new context's values; the items
        // the stages set themselves are left as they are.
        detail::set_stage_defaults();
        REQUIRE(glGetError() == GL_NO_ERROR);
        const State reset = table();
        std::vector<std::string> wrong;
        for (const detail::StateItem& item : detail::state_items())
            if (reset.at(item.name) != (item.reset != nullptr ? fresh : bound).at(item.name))
                wrong.push_back(item.name);
        CHECK(wrong == std::vector<std::string>{});
    }
    test::context().make_current();
}

TEST_CASE("queries on an adopted context leave every piece of its GL state as found", "[gl-state]")
{
    for (const Pipeline& pipeline : pipelines()) {
        INFO("pipeline: " << pipeline.name);
        test::context().make_current();
        const Found clean = run_queries(test::context(), pipeline.options, nullptr);
        REQUIRE(!clean.pair.empty());
        REQUIRE(!clean.world.empty());
        {
            const Adopted context;
            const CallerState caller;
            caller.bind();
            REQUIRE(glGetError() == GL_NO_ERROR);
            const State before = snapshot();
            const Found found = run_queries(context.adopted, pipeline.options, &caller);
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

TEST_CASE("volumes and pictures on an adopted context leave its GL state as found", "[gl-state]")
{
    test::context().make_current();
    const Measured clean = run_volumes_and_pictures(test::context(), nullptr);
    REQUIRE(clean.volumes.size() == 6);
    REQUIRE(clean.volumes[0] > 0.0);
    {
        const Adopted context;
        const CallerState caller;
        caller.bind();
        REQUIRE(glGetError() == GL_NO_ERROR);
        const Measured found = run_volumes_and_pictures(context.adopted, &caller);
        // The same numbers and pixels whatever the caller's state.
        CHECK(found.volumes == clean.volumes);
        CHECK(found.pictures == clean.pictures);
    }
    test::context().make_current();
}

TEST_CASE("a caller's program deleted while current does not make a query fail", "[gl-state]")
{
    // Legal GL: a program deleted while in use lives until it is unbound.
    // A query unbinds it, so it is gone by the time the caller's state is
    // given back, and binding its name again would be GL_INVALID_VALUE.
    test::context().make_current();
    const Found clean = run_queries(test::context(), test::options(), nullptr);
    {
        const Adopted context;
        {
            const detail::Program program = detail::link_program("test program", {"list_offsets.comp"});
            glUseProgram(program.id());
        }  // deleted here, still current
        REQUIRE(glGetError() == GL_NO_ERROR);
        Found found;
        REQUIRE_NOTHROW(found = run_queries(context.adopted, test::options(), nullptr));
        CHECK(found.pair == clean.pair);
        CHECK(glGetError() == GL_NO_ERROR);
        GLint current = -1;
        glGetIntegerv(GL_CURRENT_PROGRAM, &current);
        CHECK(current == 0);  // what GL itself leaves once the deleted program is unbound
    }
    test::context().make_current();
}

TEST_CASE("an error the caller left pending is given back, not blamed on the query", "[gl-state]")
{
    test::context().make_current();
    const Found clean = run_queries(test::context(), test::options(), nullptr);
    {
        const Adopted context;
        REQUIRE(glGetError() == GL_NO_ERROR);
        for (const GLenum error : {GLenum(GL_INVALID_ENUM), GLenum(GL_INVALID_VALUE), GLenum(GL_INVALID_OPERATION)}) {
            INFO("error " << error);
            if (error == GL_INVALID_ENUM) glEnable(GL_NONE);
            if (error == GL_INVALID_VALUE) glLineWidth(-1.0f);
            if (error == GL_INVALID_OPERATION) glEndQuery(GL_SAMPLES_PASSED);
            Found found;
            REQUIRE_NOTHROW(found = run_queries(context.adopted, test::options(), nullptr));
            CHECK(found.pair == clean.pair);
            CHECK(glGetError() == error);
            CHECK(glGetError() == GL_NO_ERROR);
        }
    }
    test::context().make_current();
}

TEST_CASE("a caller's active query or transform feedback is refused before anything is drawn", "[gl-state]")
{
    const Mesh box = [] {
        Mesh m;
        m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        return m;
    }();
    {
        const Adopted context;
        Detector detector(context.adopted);
        const Pose moved = glm::translate(Pose(1.0), glm::dvec3(0.2));
        for (const GLenum target :
             {GLenum(GL_PRIMITIVES_GENERATED), GLenum(GL_SAMPLES_PASSED), GLenum(GL_TIME_ELAPSED)}) {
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
    test::context().make_current();
}
