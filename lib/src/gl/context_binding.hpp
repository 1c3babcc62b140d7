// What ties a Detector or a World to the Context it was built on, so that a
// call from a thread where that context is not current, or after it was
// destroyed, is an error and not a silent empty answer (GL calls without
// their context do nothing, or crash inside the dispatch library). Whether
// a context is current is asked of its window system (EGL, GLX, or the
// caller's own function), never of GL.
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "abcd/context.hpp"

namespace abcd::detail {

/// The handle of the context current on the calling thread, as one window
/// system names it (eglGetCurrentContext, glXGetCurrentContext,
/// glfwGetCurrentContext...); null when it has none current.
using CurrentContext = std::function<const void*()>;

/// What a Context shares with what is built on it; expires with the Context.
struct ContextToken {
    CurrentContext current;
    const void* handle;  ///< what `current` gives while this context is current
    bool adopted;        ///< the caller's (Context::adopt_current), not abcd's own
};

/// The window system whose context is current on this thread: EGL, else
/// GLX; none when neither has one. GLX is asked only where the process has
/// loaded it already (no GLX context can be current otherwise), so that
/// abcd neither loads libGL nor needs it.
std::optional<CurrentContext> find_current_context();

class ContextBinding {
public:
    /// Throws abcd::Error unless `context` is current on this thread.
    explicit ContextBinding(const Context& context, const char* user);

    /// Throws abcd::Error naming `call` unless the context is still alive
    /// and current on this thread.
    void require_current(const char* call) const;

    /// Whether the context is alive and current on this thread (so that its
    /// objects can be deleted).
    bool current() const;

    /// Whether the context is the caller's (its GL state is given back
    /// after each call, gl_state.hpp).
    bool adopted() const { return adopted_; }

private:
    std::weak_ptr<const ContextToken> token_;
    bool adopted_;
};

}  // namespace abcd::detail
