#include "gl/gl.hpp"

#include <algorithm>
#include <cassert>
#include <string>
#include <vector>

#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "gl/shaders.hpp"

namespace abcd::detail {

namespace {
thread_local bool g_orphaned = false;
}

OrphanedObjects::OrphanedObjects() : previous_(g_orphaned) { g_orphaned = true; }
OrphanedObjects::~OrphanedObjects() { g_orphaned = previous_; }

void delete_buffer(GLuint id)
{
    if (!g_orphaned) glDeleteBuffers(1, &id);
}
void delete_texture(GLuint id)
{
    if (!g_orphaned) glDeleteTextures(1, &id);
}
void delete_framebuffer(GLuint id)
{
    if (!g_orphaned) glDeleteFramebuffers(1, &id);
}
void delete_vertex_array(GLuint id)
{
    if (!g_orphaned) glDeleteVertexArrays(1, &id);
}
void delete_query(GLuint id)
{
    if (!g_orphaned) glDeleteQueries(1, &id);
}
void delete_program(GLuint id)
{
    if (!g_orphaned) glDeleteProgram(id);
}

namespace {

void label(GLenum identifier, GLuint id, std::string_view name)
{
    glObjectLabel(identifier, id, static_cast<GLsizei>(name.size()), name.data());
}

std::string_view find_source(std::string_view file)
{
    for (const auto& source : shader_sources())
        if (source.name == file) return source.text;
    throw Error("shader '" + std::string(file) + "' is not embedded in the library");
}

// Replaces each line `#include "name"` of `text` with that embedded file,
// followed by a #line that gives the rest its own line numbers again. GLSL has
// no include of its own; this lets the shaders share one declaration of the
// data they exchange.
std::string expand_includes(std::string_view text, std::string_view file, int depth = 0)
{
    if (depth > 4) throw Error("shader '" + std::string(file) + "': includes nest too deep");
    std::string out;
    int line = 0;
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        const std::string_view row = text.substr(at, end - at);
        ++line;
        constexpr std::string_view directive = "#include \"";
        if (row.starts_with(directive) && row.ends_with('"')) {
            const std::string_view name = row.substr(directive.size(), row.size() - directive.size() - 1);
            out += expand_includes(find_source(name), name, depth + 1);
            out += "\n#line " + std::to_string(line + 1) + "\n";
        } else {
            out += row;
            out += '\n';
        }
        at = end + 1;
    }
    return out;
}

GLenum stage_of(std::string_view file)
{
    if (file.ends_with(".vert")) return GL_VERTEX_SHADER;
    if (file.ends_with(".geom")) return GL_GEOMETRY_SHADER;
    if (file.ends_with(".frag")) return GL_FRAGMENT_SHADER;
    if (file.ends_with(".comp")) return GL_COMPUTE_SHADER;
    throw Error("shader '" + std::string(file) + "': unknown stage (extension)");
}

std::string shader_log(GLuint shader)
{
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string text(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, text.data());
    return text.c_str();
}

std::string program_log(GLuint program)
{
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string text(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program, length, nullptr, text.data());
    return text.c_str();
}

}  // namespace

Buffer make_buffer(std::string_view name)
{
    GLuint id = 0;
    glCreateBuffers(1, &id);
    label(GL_BUFFER, id, name);
    return Buffer(id);
}

Texture make_texture(GLenum target, std::string_view name)
{
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    label(GL_TEXTURE, id, name);
    return Texture(id);
}

Framebuffer make_framebuffer(std::string_view name)
{
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    label(GL_FRAMEBUFFER, id, name);
    return Framebuffer(id);
}

VertexArray make_vertex_array(std::string_view name)
{
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    label(GL_VERTEX_ARRAY, id, name);
    return VertexArray(id);
}

GlQuery make_gl_query(GLenum target)
{
    GLuint id = 0;
    glCreateQueries(target, 1, &id);
    return GlQuery(id);
}

Program link_program(std::string_view name, std::span<const ShaderSource> sources, std::string_view defines)
{
    Program program(glCreateProgram());
    label(GL_PROGRAM, program.id(), name);
    std::vector<GLuint> shaders;
    auto release = [&] {
        for (GLuint shader : shaders) glDeleteShader(shader);
    };
    for (const ShaderSource& source : sources) {
        const std::string text = expand_includes(source.text, source.name);
        const GLuint shader = glCreateShader(stage_of(source.name));
        shaders.push_back(shader);
        label(GL_SHADER, shader, source.name);
        const std::string head = "#version 450 core\n" + std::string(defines) + "\n#line 1\n";
        const char* parts[] = {head.c_str(), text.data()};
        const GLint lengths[] = {static_cast<GLint>(head.size()), static_cast<GLint>(text.size())};
        glShaderSource(shader, 2, parts, lengths);
        glCompileShader(shader);
        GLint ok = GL_FALSE;
        glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
        if (ok != GL_TRUE) {
            // The library's own files are named without their folder.
            const std::string path = source.name.find('/') == std::string_view::npos
                                         ? "glsl/" + std::string(source.name)
                                         : std::string(source.name);
            const std::string message = "shader " + path + " failed to compile:\n" + shader_log(shader);
            release();
            throw Error(message);
        }
        glAttachShader(program.id(), shader);
    }
    glLinkProgram(program.id());
    release();
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) throw Error("program '" + std::string(name) + "' failed to link:\n" + program_log(program.id()));
    return program;
}

Program link_program(std::string_view name, std::initializer_list<std::string_view> files, std::string_view defines)
{
    std::vector<ShaderSource> sources;
    for (std::string_view file : files) sources.push_back({file, find_source(file)});
    return link_program(name, sources, defines);
}

const Program& ProgramCache::get(std::string_view label, std::initializer_list<std::string_view> files,
                                 const std::string& defines)
{
    std::string key = defines;
    for (const std::string_view file : files) (key += '|') += file;
    auto it = programs_.find(key);
    if (it == programs_.end()) it = programs_.emplace(key, link_program(label, files, defines)).first;
    return it->second;
}

void check_framebuffer(GLuint framebuffer, std::string_view what)
{
    const GLenum status = glCheckNamedFramebufferStatus(framebuffer, GL_DRAW_FRAMEBUFFER);
    if (status == GL_FRAMEBUFFER_COMPLETE) return;
    const char* reason = "unknown";
    switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED:
        reason = "undefined";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
        reason = "incomplete attachment";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
        reason = "missing attachment";
        break;
    case GL_FRAMEBUFFER_UNSUPPORTED:
        reason = "unsupported format combination";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
        reason = "sample counts differ";
        break;
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS:
        reason = "layer targets differ";
        break;
    default:
        break;
    }
    throw Error("framebuffer '" + std::string(what) + "' is incomplete: " + reason);
}

void check_errors(std::string_view where)
{
    GLenum first = glGetError();
    if (first == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {}
    const char* name = "error";
    switch (first) {
    case GL_INVALID_ENUM:
        name = "GL_INVALID_ENUM";
        break;
    case GL_INVALID_VALUE:
        name = "GL_INVALID_VALUE";
        break;
    case GL_INVALID_OPERATION:
        name = "GL_INVALID_OPERATION";
        break;
    case GL_INVALID_FRAMEBUFFER_OPERATION:
        name = "GL_INVALID_FRAMEBUFFER_OPERATION";
        break;
    case GL_OUT_OF_MEMORY:
        name = "GL_OUT_OF_MEMORY";
        break;
    default:
        break;
    }
    throw Error(std::string(name) + " in " + std::string(where));
}

GLint uniform(GLuint program, const char* name)
{
    const GLint location = glGetUniformLocation(program, name);
    assert(location >= 0 && "uniform missing from the shader");
    return location;
}

namespace {

void GLAPIENTRY on_debug_message(GLenum, GLenum type, GLuint, GLenum severity, GLsizei length, const GLchar* message,
                                 const void*)
{
    LogLevel level = LogLevel::Debug;
    if (type == GL_DEBUG_TYPE_ERROR || severity == GL_DEBUG_SEVERITY_HIGH)
        level = LogLevel::Error;
    else if (severity == GL_DEBUG_SEVERITY_MEDIUM)
        level = LogLevel::Warning;
    else if (severity == GL_DEBUG_SEVERITY_LOW)
        level = LogLevel::Info;
    log(level, "GL: " + std::string(message, static_cast<std::size_t>(length)));
}

}  // namespace

void install_debug_callback()
{
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(on_debug_message, nullptr);
}

}  // namespace abcd::detail
