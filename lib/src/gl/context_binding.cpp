#include "gl/context_binding.hpp"

#include <dlfcn.h>
#include <epoxy/egl.h>

#include <string>

#include "abcd/error.hpp"

namespace abcd::detail {

namespace {

// glXGetCurrentContext from a libGLX or libGL the process has loaded (a
// GLX context's maker loaded one), or null. The handle is kept, so that the
// function stays loaded.
using GlxGetCurrentContext = void* (*)();

GlxGetCurrentContext loaded_glx()
{
    for (const char* library : {"libGLX.so.0", "libGL.so.1"})
        if (void* handle = dlopen(library, RTLD_LAZY | RTLD_NOLOAD))
            if (void* symbol = dlsym(handle, "glXGetCurrentContext"))
                return reinterpret_cast<GlxGetCurrentContext>(symbol);
    return nullptr;
}

}  // namespace

std::optional<CurrentContext> find_current_context()
{
    if (eglGetCurrentContext() != EGL_NO_CONTEXT)
        return CurrentContext([] { return static_cast<const void*>(eglGetCurrentContext()); });
    if (const GlxGetCurrentContext glx = loaded_glx(); glx != nullptr && glx() != nullptr)
        return CurrentContext([glx] { return static_cast<const void*>(glx()); });
    return std::nullopt;
}

ContextBinding::ContextBinding(const Context& context, const char* user)
    : token_(context.token()), adopted_(context.token() && context.token()->adopted)
{
    if (!context.token()) throw Error(std::string(user) + ": the Context was moved from");
    if (!current())
        throw Error(std::string(user) + ": its Context is not current on this thread (Context::make_current)");
}

bool ContextBinding::current() const
{
    const std::shared_ptr<const ContextToken> token = token_.lock();
    return token && token->current() == token->handle;
}

void ContextBinding::require_current(const char* call) const
{
    const std::shared_ptr<const ContextToken> token = token_.lock();
    if (!token) throw Error(std::string(call) + ": its Context was destroyed");
    if (token->current() != token->handle)
        throw Error(std::string(call) +
                    ": its Context is not current on this thread (make it current there, or give each thread "
                    "its own Context and Detector)");
}

}  // namespace abcd::detail
