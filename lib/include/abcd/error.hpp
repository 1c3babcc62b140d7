// abcd: runtime errors (bad input, no GL 4.5, shader or framebuffer failure).
#pragma once
#include "abcd/export.hpp"

#include <stdexcept>
#include <string>

namespace abcd {

/// Thrown for every runtime failure the caller can cause or meet: bad meshes
/// and options, unreadable files, a missing EGL display, GL below 4.5, a
/// shader that does not compile. The message names the cause and the object.
/// Programmer errors (broken internal invariants) are asserts instead.
class ABCD_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The caller's input is at fault: a mesh, pose, option, file or scene that
/// abcd refuses (collide exits 2 for these, 1 for the other errors).
class ABCD_API InputError : public Error {
public:
    using Error::Error;
};

}  // namespace abcd
