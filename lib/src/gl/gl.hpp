// Move-only RAII wrappers for GL objects, checked calls and program building.
// Objects are made and filled through GL 4.5 direct state access; the stages
// still bind what they draw or dispatch with and set their own state first
// (gl_state.hpp), and leave it set: on a context adopted from the caller,
// each public entry point gives its state back as it was found.
#pragma once

#include <epoxy/gl.h>

#include <initializer_list>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "gl/shaders.hpp"

namespace abcd::detail {

/// One GL object name with its deleter; move-only, deletes on destruction.
template <void (*Delete)(GLuint)>
class Handle {
public:
    Handle() = default;
    explicit Handle(GLuint id) : id_(id) {}
    Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
    Handle& operator=(Handle&& other) noexcept
    {
        if (this != &other) {
            reset();
            id_ = std::exchange(other.id_, 0);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }

    GLuint id() const { return id_; }
    explicit operator bool() const { return id_ != 0; }
    void reset()
    {
        if (id_ != 0) Delete(id_);
        id_ = 0;
    }

private:
    GLuint id_ = 0;
};

/// While one lives on this thread, handles are forgotten, not deleted: for
/// objects whose context was destroyed (it took them along) or is not
/// current here (deleting would hit another context's names, or none).
class OrphanedObjects {
public:
    OrphanedObjects();
    ~OrphanedObjects();
    OrphanedObjects(const OrphanedObjects&) = delete;
    OrphanedObjects& operator=(const OrphanedObjects&) = delete;

private:
    bool previous_;
};

void delete_buffer(GLuint id);
void delete_texture(GLuint id);
void delete_framebuffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_query(GLuint id);
void delete_program(GLuint id);

using Buffer = Handle<delete_buffer>;
using Texture = Handle<delete_texture>;
using Framebuffer = Handle<delete_framebuffer>;
using VertexArray = Handle<delete_vertex_array>;
using GlQuery = Handle<delete_query>;
using Program = Handle<delete_program>;

// Creation through DSA, with a KHR_debug label so debug output names the object.
Buffer make_buffer(std::string_view label);
Texture make_texture(GLenum target, std::string_view label);
Framebuffer make_framebuffer(std::string_view label);
VertexArray make_vertex_array(std::string_view label);
GlQuery make_gl_query(GLenum target);

/// Links a program from embedded glsl/ files (stage from the extension:
/// .vert .geom .frag .comp). Each file gets "#version 450 core", then
/// `defines` (lines like "#define X 1"), then "#line 1", so log line numbers
/// are the file's. Throws abcd::Error with the file name and the driver's log.
Program link_program(std::string_view label, std::initializer_list<std::string_view> files,
                     std::string_view defines = {});

/// The same from sources the caller holds (the tests' own shaders), named by
/// their path from the repository's root; their `#include`s still come from
/// the embedded glsl/ files.
Program link_program(std::string_view label, std::span<const ShaderSource> sources, std::string_view defines = {});

/// Programs linked on first use, one per set of files and defines: the
/// shaders are specialised by link-time constants, and a query links only
/// the variants it uses.
class ProgramCache {
public:
    const Program& get(std::string_view label, std::initializer_list<std::string_view> files,
                       const std::string& defines);

private:
    std::map<std::string, Program> programs_;
};

/// Throws abcd::Error naming `what` if the framebuffer is not complete.
void check_framebuffer(GLuint framebuffer, std::string_view what);

/// Throws abcd::Error naming `where` if glGetError reports anything. Called
/// at the end of each stage: cheap, and catches what KHR_debug would log.
void check_errors(std::string_view where);

/// Uniform location that must exist (a typo or an optimised-out uniform is a
/// programmer error worth failing on).
GLint uniform(GLuint program, const char* name);

/// Routes KHR_debug output to abcd::log (debug contexts only).
void install_debug_callback();

}  // namespace abcd::detail
