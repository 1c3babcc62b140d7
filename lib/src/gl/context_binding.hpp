// What ties a Detector or a World to the Context it was built on, so that a
// call from a thread where that context is not current, or after it was
// destroyed, is an error and not a silent empty answer (GL calls without
// their context do nothing, or crash inside the dispatch library).
#pragma once

#include <memory>

#include "abcd/context.hpp"

namespace abcd::detail {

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

private:
    std::weak_ptr<const void> alive_;
    void* egl_context_;
};

}  // namespace abcd::detail
