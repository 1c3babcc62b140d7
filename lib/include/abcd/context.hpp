// abcd: the OpenGL 4.5 core context the detector runs on (headless EGL, or the caller's).
#pragma once
#include "abcd/export.hpp"

#include <functional>
#include <memory>
#include <string>

namespace abcd {

namespace detail {
class ContextBinding;
struct ContextToken;
}  // namespace detail

/// How a headless context is found.
enum class Platform {
    Auto,         ///< ABCD_PLATFORM if set, else a hardware EGL device if there is one, else surfaceless
    Device,       ///< EGL_EXT_platform_device: a GPU without a display (NVIDIA, Mesa drivers)
    Surfaceless,  ///< EGL_MESA_platform_surfaceless: Mesa's llvmpipe (CI, machines without a GPU)
};

struct ContextOptions {
    /// Platform::Auto reads the environment variable ABCD_PLATFORM
    /// ("device", "surfaceless" or "auto") so that a program can be steered
    /// without a rebuild; an explicit platform here wins over the variable.
    Platform platform = Platform::Auto;
    /// Index among the EGL devices (Platform::Device only). -1: the first
    /// hardware device, or with none the first device at all.
    int device = -1;
    /// Worker threads for Mesa's software renderer, llvmpipe (its
    /// LP_NUM_THREADS), where this call is the first in the process to open
    /// the EGL display (it is shared, and llvmpipe reads the count once):
    /// -1, the default, takes LP_NUM_THREADS where the environment sets it,
    /// else 0: llvmpipe renders and runs compute shaders on the calling
    /// thread. A query then makes no hand-off to another thread (each costs
    /// 15-45 us on llvmpipe, several a query) and uses one core, as the CPU
    /// methods it is compared with do; workers shorten only queries whose
    /// A-buffers span several of llvmpipe's 64x64 tiles, for more CPU time
    /// (docs/llvmpipe.md has the measurements). N > 0: N workers. Other
    /// renderers ignore it.
    int renderer_threads = -1;
    /// A KHR_debug context whose messages reach abcd::log. Defaults to on
    /// where the caller's code is compiled without NDEBUG (a debug build of
    /// the program that includes this header), off in release builds.
    bool debug = default_debug();

    static constexpr bool default_debug()
    {
#ifdef NDEBUG
        return false;
#else
        return true;
#endif
    }
};

/// An OpenGL 4.5 core context, current on the calling thread while the
/// detector uses it. Move-only; destroying an owned context releases it.
class ABCD_API Context {
public:
    /// Creates a headless context (no window, no surface) and makes it current
    /// in place of the OpenGL context current on this thread, if any; when
    /// the Context is destroyed on that thread while still current, the
    /// one it replaced is made current again (if it still exists; else none).
    /// Throws abcd::Error when there is no EGL display on the chosen platform
    /// or the driver offers less than OpenGL 4.5 core (the message says what
    /// was found).
    static Context create(const ContextOptions& options = {});

    /// Wraps the OpenGL 4.5 core context current on this thread, the
    /// caller's own (a window's, a GPU simulation's), found as the current
    /// EGL context, else the current GLX one (GLFW, SDL and Qt make one or
    /// the other on Linux). abcd never destroys it, and every call on it
    /// gives the caller's GL state back as it found it (docs/robustness.md).
    /// Throws abcd::Error if neither EGL nor GLX has a context current
    /// (another window system's: use the overload below) or it is below
    /// OpenGL 4.5 core.
    static Context adopt_current();

    /// The same for a context of any window system: `current_context`
    /// returns the handle of the context current on the calling thread, or
    /// null for none (glfwGetCurrentContext, SDL_GL_GetCurrentContext, or a
    /// lambda around QOpenGLContext::currentContext). abcd calls it here and
    /// at every call of a Detector, World or picture on the Context, which
    /// it refuses where the handle is not the one it had here. GL itself is
    /// reached through libepoxy, which on Linux finds it in EGL and GLX
    /// contexts.
    static Context adopt_current(std::function<const void*()> current_context);

    Context(Context&&) noexcept;
    Context& operator=(Context&&) noexcept;
    ~Context();

    /// Makes the context current on the calling thread (owned contexts only;
    /// an adopted one is the caller's to bind).
    void make_current() const;

    std::string renderer() const;  ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string version() const;   ///< GL_VERSION
    std::string platform() const;  ///< "surfaceless", "device N" or "adopted"
    /// llvmpipe's worker threads in this process (ContextOptions::
    /// renderer_threads), counted from the threads llvmpipe names
    /// "llvmpipe-N"; -1 where the renderer is not llvmpipe or the threads
    /// cannot be counted (no /proc).
    int renderer_threads() const;

private:
    friend class detail::ContextBinding;
    struct State;
    explicit Context(std::unique_ptr<State> state);
    std::shared_ptr<const detail::ContextToken> token() const;  // null once moved from
    std::unique_ptr<State> state_;
};

}  // namespace abcd
