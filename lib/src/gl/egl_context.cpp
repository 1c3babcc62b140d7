// Headless OpenGL 4.5 core through EGL: the device platform for a GPU, Mesa's
// surfaceless platform for llvmpipe; and the caller's context, adopted. Only
// epoxy's headers: adding <EGL/egl.h> beside them redeclares the khronos types.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/context_binding.hpp"
#include "gl/gl.hpp"

namespace abcd {

struct Context::State {
    // An owned context's; an adopted one is known by its token only.
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;
    bool owned = false;
    // Expires with the context: what a Detector or World checks before it calls GL.
    std::shared_ptr<const detail::ContextToken> token;
    // An owned context: what was current (OpenGL API) on the creating
    // thread before create() made this one current, given back when it ends.
    struct Binding {
        EGLDisplay display = EGL_NO_DISPLAY;
        EGLSurface draw = EGL_NO_SURFACE, read = EGL_NO_SURFACE;
        EGLContext context = EGL_NO_CONTEXT;
    } before;

    ~State()
    {
        if (!owned) return;
        if (context != EGL_NO_CONTEXT) {
            if (eglGetCurrentContext() == context) {
                // The caller's context again if it still exists, else none.
                const bool restored = before.context != EGL_NO_CONTEXT &&
                                      eglMakeCurrent(before.display, before.draw, before.read, before.context);
                if (!restored) eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            }
            eglDestroyContext(display, context);
        }
        // No eglTerminate: an EGLDisplay is shared by everything in the
        // process that asked for the same platform, and terminating it would
        // destroy those contexts too (another abcd context, the caller's).
    }
};

namespace {

bool has_extension(const char* list, const char* name)
{
    if (list == nullptr) return false;
    const std::size_t length = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += length)
        if ((p == list || p[-1] == ' ') && (p[length] == ' ' || p[length] == '\0')) return true;
    return false;
}

std::string egl_error_text()
{
    const EGLint error = eglGetError();
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "EGL error 0x%04X", static_cast<unsigned>(error));
    return buffer;
}

Platform platform_from_environment()
{
    const char* value = std::getenv("ABCD_PLATFORM");
    if (value == nullptr || *value == '\0' || std::strcmp(value, "auto") == 0) return Platform::Auto;
    if (std::strcmp(value, "device") == 0) return Platform::Device;
    if (std::strcmp(value, "surfaceless") == 0) return Platform::Surfaceless;
    throw InputError(std::string("ABCD_PLATFORM='") + value + "' is not one of auto, device, surfaceless");
}

// Mesa marks llvmpipe's EGL device with EGL_MESA_device_software; any other is hardware.
bool is_software_device(EGLDeviceEXT device)
{
    return has_extension(eglQueryDeviceStringEXT(device, EGL_EXTENSIONS), "EGL_MESA_device_software");
}

std::vector<EGLDeviceEXT> egl_devices()
{
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_extension(client, "EGL_EXT_platform_device") || !has_extension(client, "EGL_EXT_device_enumeration"))
        return {};
    EGLint count = 0;
    if (!eglQueryDevicesEXT(0, nullptr, &count) || count <= 0) return {};
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    eglQueryDevicesEXT(count, devices.data(), &count);
    devices.resize(static_cast<std::size_t>(count));
    return devices;
}

// The GL version string of whatever context the driver gives without asking
// for 4.5 core, so that the error can say what was found.
std::string probe_version(EGLDisplay display)
{
    if (!eglBindAPI(EGL_OPENGL_API)) return "no desktop OpenGL API";
    const EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) return "no OpenGL context at all (" + egl_error_text() + ")";
    std::string found = "unknown";
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
        if (version != nullptr) found = version;
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display, context);
    return found;
}

// An environment variable set for one scope and given back after: llvmpipe
// reads LP_NUM_THREADS when eglInitialize creates its screen, and the
// caller's environment stays as it was.
class ScopedVariable {
public:
    ScopedVariable(const char* name, const std::string& value) : name_(name)
    {
        if (const char* old = std::getenv(name)) old_ = old;
        setenv(name, value.c_str(), 1);
    }
    ~ScopedVariable()
    {
        if (old_)
            setenv(name_, old_->c_str(), 1);
        else
            unsetenv(name_);
    }
    ScopedVariable(const ScopedVariable&) = delete;
    ScopedVariable& operator=(const ScopedVariable&) = delete;

private:
    const char* name_;
    std::optional<std::string> old_;
};

// LP_NUM_THREADS for eglInitialize: ContextOptions::renderer_threads, or
// the environment's, or 0.
std::string renderer_threads_value(int requested)
{
    if (requested >= 0) return std::to_string(requested);
    const char* set = std::getenv("LP_NUM_THREADS");
    return set != nullptr && *set != '\0' ? set : "0";
}

void require_gl45(const std::string& where)
{
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    if (major * 10 + minor < 45)
        throw Error("OpenGL 4.5 core is required; " + where + " offers " +
                    (version != nullptr ? version : "no version string"));
}

}  // namespace

Context::Context(std::unique_ptr<State> state) : state_(std::move(state)) {}
Context::Context(Context&&) noexcept = default;
Context& Context::operator=(Context&&) noexcept = default;
Context::~Context() = default;

Context Context::create(const ContextOptions& options)
{
    Platform platform = options.platform;
    if (platform == Platform::Auto) platform = platform_from_environment();

    auto state = std::make_unique<State>();
    state->owned = true;
    const auto devices = egl_devices();
    if (platform != Platform::Surfaceless) {
        int chosen = options.device;
        if (chosen < 0)
            for (std::size_t i = 0; i < devices.size() && chosen < 0; ++i)
                if (!is_software_device(devices[i])) chosen = static_cast<int>(i);
        if (chosen < 0 && platform == Platform::Device && !devices.empty()) chosen = 0;
        if (chosen >= static_cast<int>(devices.size()))
            throw Error("EGL device " + std::to_string(chosen) + " requested but there are " +
                        std::to_string(devices.size()));
        if (chosen >= 0) {
            state->display =
                eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(chosen)], nullptr);
            state->platform = "device " + std::to_string(chosen);
        } else if (platform == Platform::Device) {
            throw Error("no EGL device found (EGL_EXT_platform_device); try ABCD_PLATFORM=surfaceless");
        }
    }
    if (state->display == EGL_NO_DISPLAY) {
        if (!has_extension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless"))
            throw Error("no EGL display: neither a hardware EGL device nor Mesa's surfaceless "
                        "platform is available (is Mesa's libegl-mesa0 installed?)");
        state->display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        state->platform = "surfaceless";
    }
    if (state->display == EGL_NO_DISPLAY)
        throw Error("cannot open the EGL " + state->platform + " display: " + egl_error_text());
    EGLint major = 0, minor = 0;
    {
        const ScopedVariable threads("LP_NUM_THREADS", renderer_threads_value(options.renderer_threads));
        if (!eglInitialize(state->display, &major, &minor))
            throw Error("cannot initialise the EGL " + state->platform + " display: " + egl_error_text());
    }
    if (!has_extension(eglQueryString(state->display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context") ||
        !has_extension(eglQueryString(state->display, EGL_EXTENSIONS), "EGL_KHR_no_config_context"))
        throw Error("the EGL " + state->platform +
                    " display lacks EGL_KHR_surfaceless_context or EGL_KHR_no_config_context");
    if (!eglBindAPI(EGL_OPENGL_API))
        throw Error("the EGL " + state->platform + " display has no desktop OpenGL: " + egl_error_text());

    const EGLint attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,
        4,
        EGL_CONTEXT_MINOR_VERSION,
        5,
        EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
        EGL_CONTEXT_OPENGL_DEBUG,
        options.debug ? EGL_TRUE : EGL_FALSE,
        EGL_NONE,
    };
    state->context = eglCreateContext(state->display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (state->context == EGL_NO_CONTEXT) {
        const std::string error = egl_error_text();
        throw Error("OpenGL 4.5 core is required; the EGL " + state->platform + " display offers " +
                    probe_version(state->display) + " (" + error + ")");
    }
    state->before = {eglGetCurrentDisplay(), eglGetCurrentSurface(EGL_DRAW), eglGetCurrentSurface(EGL_READ),
                     eglGetCurrentContext()};
    if (!eglMakeCurrent(state->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state->context))
        throw Error("cannot make the OpenGL context current: " + egl_error_text());
    require_gl45("the EGL " + state->platform + " display");
    if (options.debug) detail::install_debug_callback();
    state->token = std::make_shared<const detail::ContextToken>(
        detail::ContextToken{[] { return static_cast<const void*>(eglGetCurrentContext()); }, state->context, false});
    return Context(std::move(state));
}

Context Context::adopt_current()
{
    std::optional<detail::CurrentContext> current = detail::find_current_context();
    if (!current)
        throw Error("no EGL or GLX context is current on this thread (for another window system's, pass "
                    "Context::adopt_current a function that returns its current context)");
    return adopt_current(std::move(*current));
}

Context Context::adopt_current(std::function<const void*()> current_context)
{
    // GL calls without a current context are undefined: the window system
    // is asked first.
    const void* handle = current_context ? current_context() : nullptr;
    if (handle == nullptr)
        throw Error("Context::adopt_current: the function it was given finds no context current on this thread");
    require_gl45("the current context");
    auto state = std::make_unique<State>();
    state->platform = "adopted";
    state->token =
        std::make_shared<const detail::ContextToken>(detail::ContextToken{std::move(current_context), handle, true});
    return Context(std::move(state));
}

std::shared_ptr<const detail::ContextToken> Context::token() const { return state_ ? state_->token : nullptr; }

void Context::make_current() const
{
    if (!state_->owned) return;
    if (!eglMakeCurrent(state_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, state_->context))
        throw Error("cannot make the OpenGL context current: " + egl_error_text());
}

std::string Context::renderer() const
{
    const auto* text = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return text != nullptr ? text : "";
}

std::string Context::version() const
{
    const auto* text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return text != nullptr ? text : "";
}

std::string Context::platform() const { return state_->platform; }

int Context::renderer_threads() const
{
    if (renderer().rfind("llvmpipe", 0) != 0) return -1;
    std::error_code error;
    std::filesystem::directory_iterator tasks("/proc/self/task", error);
    if (error) return -1;
    int workers = 0;
    for (const auto& task : tasks) {
        std::string name;
        std::getline(std::ifstream(task.path() / "comm"), name);
        if (name.rfind("llvmpipe-", 0) == 0) ++workers;
    }
    return workers;
}

}  // namespace abcd
