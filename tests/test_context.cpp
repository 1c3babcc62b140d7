// The headless context, adopting the caller's context, debug output, GL error paths.
#include <catch2/catch.hpp>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "abcd/mesh_file.hpp"
#include "gl/gl.hpp"
#include "gl_fixture.hpp"

using namespace abcd;

TEST_CASE("a headless context offers OpenGL 4.5 core and names its renderer", "[context]")
{
    const Context& context = test::context();
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    CHECK(major * 10 + minor >= 45);
    CHECK((profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0);
    CHECK(!context.renderer().empty());
    CHECK(!context.platform().empty());
}

TEST_CASE("llvmpipe renders on the calling thread unless LP_NUM_THREADS or the options ask for workers", "[context]")
{
    // The fixture's context is the process's first: its display was opened
    // under the default policy, and the environment was given back after.
    const char* set = std::getenv("LP_NUM_THREADS");
    const Context& context = test::context();
    CHECK((std::getenv("LP_NUM_THREADS") == nullptr) == (set == nullptr));
    if (context.renderer().rfind("llvmpipe", 0) != 0) {
        CHECK(context.renderer_threads() == -1);
        return;
    }
    CHECK(context.renderer_threads() == (set != nullptr && *set != '\0' ? std::atoi(set) : 0));
}

TEST_CASE("the caller's current EGL context can be adopted and used", "[context]")
{
    // A context made by hand, as a simulation that owns one would.
    const EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    REQUIRE(display != EGL_NO_DISPLAY);
    REQUIRE(eglInitialize(display, nullptr, nullptr));
    REQUIRE(eglBindAPI(EGL_OPENGL_API));
    const EGLint attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    const EGLContext own = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    REQUIRE(own != EGL_NO_CONTEXT);
    REQUIRE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, own));
    {
        const Context adopted = Context::adopt_current();
        CHECK(adopted.platform() == "adopted");
        Detector detector(adopted);
        const Mesh bunny = load_mesh(std::string(ABCD_DATA_DIR) + "/bunny.obj");
        Pose moved(1.0);
        moved[3][0] = 0.3;
        const Result result = detector.collide(bunny, Pose(1.0), bunny, moved);
        CHECK(!result.pairs.empty());
    }
    // abcd left the caller's context alone.
    CHECK(eglGetCurrentContext() == own);
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, own);
    test::context().make_current();
}

TEST_CASE("with no current context, adopting is a clear error", "[context]")
{
    test::context();
    const EGLDisplay display = eglGetCurrentDisplay();
    const EGLContext current = eglGetCurrentContext();
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    CHECK_THROWS_WITH(Context::adopt_current(), Catch::Contains("no EGL or GLX context is current"));
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, current);
}

TEST_CASE("a debug context sends KHR_debug messages to abcd's log", "[context]")
{
    std::vector<std::string> messages;
    set_log_handler([&](LogLevel, std::string_view text) { messages.emplace_back(text); });
    {
        ContextOptions options;
        options.debug = true;
        options.platform = Platform::Surfaceless;
        const Context context = Context::create(options);
        glBindBuffer(0x1234, 0);  // not a buffer target: GL_INVALID_ENUM
        CHECK_THROWS_WITH(detail::check_errors("a bad bind"), Catch::Contains("GL_INVALID_ENUM"));
    }
    set_log_handler({});
    test::context().make_current();
    REQUIRE(!messages.empty());
    CHECK_THAT(messages.front(), Catch::StartsWith("GL: "));
}

TEST_CASE("a shader that fails to compile names its glsl file", "[context]")
{
    test::context();
    // pcs_reduce.geom needs PCS_PER_ROUND and ABUFFER_LISTS from its defines.
    CHECK_THROWS_WITH(detail::link_program("broken", {"pcs_reduce.vert", "pcs_reduce.geom"}),
                      Catch::Contains("glsl/pcs_reduce.geom") && Catch::Contains("failed to compile"));
    CHECK_THROWS_WITH(detail::link_program("missing", {"no_such_shader.frag"}), Catch::Contains("no_such_shader.frag"));
}

TEST_CASE("a context made while another is current gives that one back when it ends", "[context]")
{
    test::context().make_current();
    const EGLContext caller = eglGetCurrentContext();
    REQUIRE(caller != EGL_NO_CONTEXT);
    {
        const Context mine = Context::create();
        CHECK(eglGetCurrentContext() != caller);
    }
    CHECK(eglGetCurrentContext() == caller);
    // Still usable as the caller left it.
    Detector detector(test::context());
    (void)detector;
    // Made with none current: none afterwards.
    eglMakeCurrent(eglGetCurrentDisplay(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    {
        const Context mine = Context::create();
    }
    CHECK(eglGetCurrentContext() == EGL_NO_CONTEXT);
    test::context().make_current();
}
