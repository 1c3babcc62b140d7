// A GLFW window's OpenGL 4.5 core context, which GLFW makes through GLX on
// X11, adopted by abcd (Context::adopt_current): the pair query finds on it
// what it finds on abcd's own EGL context, the window's GL state is as the
// program left it, and a call while the window's context is not current is
// refused. ctest runs it under a headless X server (xvfb-run); without an X
// display it exits 77, which ctest reports as skipped.
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <epoxy/glx.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/mesh.hpp"
#include "abcd/mesh_file.hpp"
#include "abcd/options.hpp"
#include "gl/gl_state.hpp"

using namespace abcd;

namespace {

int failures = 0;

void check(bool ok, const std::string& what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    if (!ok) ++failures;
}

using State = std::vector<detail::StateItem::Values>;

// Every item of the state table abcd saves for an adopted context.
State table()
{
    State state;
    for (const detail::StateItem& item : detail::state_items()) state.push_back(item.read());
    return state;
}

// Some of a window's own state, away from GL's defaults and from what the
// stages set: the query must neither see it nor leave it changed.
void set_window_state()
{
    glViewport(3, 5, 41, 27);
    glEnable(GL_SCISSOR_TEST);
    glScissor(1, 2, 13, 11);
    glEnable(GL_STENCIL_TEST);
    glEnable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glEnable(GL_RASTERIZER_DISCARD);
    glColorMask(GL_FALSE, GL_TRUE, GL_FALSE, GL_TRUE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glClipControl(GL_UPPER_LEFT, GL_ZERO_TO_ONE);
    glPixelStorei(GL_PACK_ALIGNMENT, 8);
    glDepthRange(0.25, 0.5);
}

}  // namespace

int main()
{
    const Mesh bunny = load_mesh(std::string(ABCD_DATA_DIR) + "/bunny.obj");
    Pose moved(1.0);
    moved[3][0] = 0.3;

    // The default pipeline, and the paper's, which draws every triangle
    // (the default rasterises many in a compute shader).
    Options paper;
    paper.abuffer = ABufferKind::Stencil;
    paper.reduction = Reduction::TransformFeedback;
    const Options pipelines[] = {Options(), paper};
    const char* names[] = {"default pipeline", "stencil routing + feedback"};

    // The reference: the same queries on abcd's own (EGL) context, made and
    // released before the window's is current (a thread has one current
    // context, of one window system, at a time).
    std::vector<TrianglePair> expected[2];
    {
        const Context own = Context::create();
        Detector detector(own);
        for (int p = 0; p < 2; ++p) {
            expected[p] = detector.collide(bunny, Pose(1.0), bunny, moved, pipelines[p]).pairs;
            std::printf("abcd's own context (%s), %s: %zu pairs\n", own.platform().c_str(), names[p],
                        expected[p].size());
            check(!expected[p].empty(), std::string(names[p]) + ": the query finds pairs on abcd's own EGL context");
        }
    }

    if (!glfwInit()) {
        const char* display = std::getenv("DISPLAY");
        std::printf("skipped: GLFW opens no X display (DISPLAY=%s)\n", display != nullptr ? display : "");
        return 77;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    GLFWwindow* window = glfwCreateWindow(64, 64, "abcd adopts this window's context", nullptr, nullptr);
    if (window == nullptr) {
        std::printf("FAILED: GLFW made no OpenGL 4.5 core window\n");
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    std::printf("the window's context: OpenGL %s on %s\n", reinterpret_cast<const char*>(glGetString(GL_VERSION)),
                reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    check(glXGetCurrentContext() != nullptr && eglGetCurrentContext() == EGL_NO_CONTEXT,
          "the window's context is a GLX context, not an EGL one");

    set_window_state();
    check(glGetError() == GL_NO_ERROR, "the window's state is set without errors");
    const State before = table();
    {
        // Found by abcd (GLX), and through the caller's own function.
        const Context found = Context::adopt_current();
        const Context told = Context::adopt_current(glfwGetCurrentContext);
        for (const Context* context : {&found, &told}) {
            const char* how = context == &found ? "adopt_current()" : "adopt_current(glfwGetCurrentContext)";
            Detector detector(*context);
            for (int p = 0; p < 2; ++p) {
                const Result result = detector.collide(bunny, Pose(1.0), bunny, moved, pipelines[p]);
                const std::string what = std::string(how) + ", " + names[p];
                std::printf("%s: %zu pairs\n", what.c_str(), result.pairs.size());
                check(result.pairs == expected[p], what + ": the pairs of abcd's own EGL context");
                check(table() == before, what + ": the window's GL state as it was (" + std::to_string(before.size()) +
                                             " items of the state table)");
            }

            glfwMakeContextCurrent(nullptr);
            bool refused = false;
            try {
                detector.collide(bunny, Pose(1.0), bunny, moved);
            } catch (const Error& e) {
                refused = std::string(e.what()).find("not current") != std::string::npos;
            }
            check(refused, std::string(how) + ": a query with the window's context not current is refused");
            glfwMakeContextCurrent(window);
        }
    }
    check(glGetError() == GL_NO_ERROR, "no GL error left for the window");
    glfwDestroyWindow(window);
    glfwTerminate();
    std::printf("%s\n", failures == 0 ? "passed" : "FAILED");
    return failures == 0 ? 0 : 1;
}
