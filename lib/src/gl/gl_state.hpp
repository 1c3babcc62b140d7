// The GL context state the library's stages change or rely on, in one table
// (kState in gl_state.cpp): each stage sets what it relies on at its entry
// (set_stage_defaults, then its own settings), and on a context adopted
// from the caller (Context::adopt_current) each public call gives the
// caller's values of the table back as it found them (CallerStateGuard).
#pragma once

#include <epoxy/gl.h>

#include <span>
#include <vector>

namespace abcd::detail {

class ContextBinding;

/// One row of the table: a piece of context state (or a group written
/// together, such as every viewport) that a stage changes or relies on.
struct StateItem {
    /// Every value GL gives for the item, in a fixed order: exact for GL's
    /// integers, enums, booleans, floats and doubles (buffer offsets too,
    /// below 2^53).
    using Values = std::vector<double>;

    const char* name;  ///< for messages and tests, e.g. "stencil test"
    Values (*read)();
    void (*write)(const Values&);
    /// Sets the value every stage assumes (GL's initial one); null where
    /// each stage that depends on the item sets it itself.
    void (*reset)();
};

/// The table, in the order CallerStateGuard writes the values back (where
/// one write changes another item, the one it changes comes after). The
/// state it does not name is state no stage changes or depends on: buffers,
/// textures and framebuffers are made and filled through direct state
/// access, and a draw depends on nothing else (see the comments in kState).
std::span<const StateItem> state_items();

/// Resets every item of the table that has a reset: what each stage calls
/// first at its entry, so that neither the caller nor an earlier stage can
/// change what it finds. Some 45 state calls, most of which Mesa returns
/// from at once where the value is already set.
void set_stage_defaults();

/// On an adopted context, saves every item of the table on construction and
/// writes it back on destruction (also when a query throws); on a context
/// abcd made, whose state is abcd's own, does nothing. The context must be
/// current.
///
/// Errors the caller left pending are taken on entry (so that the library's
/// own checks see only its own) and raised again on exit with calls that
/// have no other effect. A caller's active query (samples, primitives,
/// time) or unpaused transform feedback would count or capture the
/// library's work: the constructor throws abcd::Error for them, changing
/// nothing. Not copyable or movable (it belongs to one scope).
class CallerStateGuard {
public:
    explicit CallerStateGuard(const ContextBinding& context);
    ~CallerStateGuard();
    CallerStateGuard(const CallerStateGuard&) = delete;
    CallerStateGuard& operator=(const CallerStateGuard&) = delete;

private:
    bool adopted_;
    std::vector<StateItem::Values> saved_;  ///< one per item of the table
    std::vector<GLenum> caller_errors_;     ///< pending on entry, raised again on exit
};

}  // namespace abcd::detail
