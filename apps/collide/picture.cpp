#include "picture.hpp"

#include <epoxy/gl.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include "abcd/error.hpp"
#include "cli.hpp"

namespace collide {

void add_picture_options(CLI::App& app, PictureArguments& args)
{
    app.add_option("--picture", args.picture,
                   "write a PNG of both meshes, colliding triangles highlighted, intersection segments drawn")
        ->check(non_empty_path());
    app.add_option("--picture-dir", args.picture_dir,
                   "with --scene: write DIR/frame_00000.png, ... one picture a frame (DIR is created)")
        ->check(non_empty_path());
    app.add_option("--picture-view", args.view,
                   "AZ,EL degrees: the camera's azimuth (from +z towards +x) and elevation (towards +y) seen from "
                   "what it looks at (default: of 16 views from above, the one that shows the most highlight; "
                   "--scene: 30,25)");
    app.add_option("--picture-size", args.size, "W,H pixels of the picture, 16 to 8192 each (default: 800,600)");
    app.add_option("--export", args.export_path,
                   "write both meshes in world coordinates with a colour a face (colliding ones highlighted), in "
                   "the format assimp writes for the extension (.ply: vertex colours)")
        ->check(non_empty_path());
}

std::string picture_misuse(const PictureArguments& args, bool scene)
{
    if (scene && !args.picture.empty()) return "--scene takes --picture-dir DIR, not --picture";
    if (scene && !args.export_path.empty()) return "--export needs meshes (A and B, or --self A), not --scene";
    if (!scene && !args.picture_dir.empty()) return "--picture-dir needs --scene (--picture FILE for two meshes)";
    if (args.picture.empty() && args.picture_dir.empty() && (!args.view.empty() || !args.size.empty()))
        return std::string(!args.view.empty() ? "--picture-view" : "--picture-size") +
               " needs --picture FILE (or --picture-dir DIR with --scene)";
    return {};
}

View parse_view(const PictureArguments& args)
{
    View view;
    if (!args.size.empty()) {
        const auto size = numbers(args.size, 2, "--picture-size");
        for (const double side : size)
            if (side != std::floor(side) || side < 16 || side > 8192)
                throw CLI::ValidationError("--picture-size",
                                           "'" + args.size + "' is not two whole numbers from 16 to 8192");
        view.width = static_cast<int>(size[0]);
        view.height = static_cast<int>(size[1]);
    }
    if (!args.view.empty()) {
        const auto angles = numbers(args.view, 2, "--picture-view");
        if (std::abs(angles[1]) > 90.0)
            throw CLI::ValidationError("--picture-view", "'" + args.view + "': the elevation is not from -90 to 90");
        view.azimuth = angles[0];
        view.elevation = angles[1];
    }
    return view;
}

namespace {

struct Box {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
    void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    bool empty() const { return lo.x > hi.x; }
    glm::dvec3 centre() const { return (lo + hi) * 0.5; }
    double radius() const { return glm::length(hi - lo) * 0.5; }
};

glm::dvec3 world(const abcd::Pose& pose, const glm::vec3& p)
{
    return glm::dvec3(pose * glm::dvec4(glm::dvec3(p), 1.0));
}

// One vertex of the picture: unshared, so that each face carries its own
// normal and colour (flat shading without a geometry shader).
struct Vertex {
    glm::vec3 position, normal, colour;
};

// A GL name and its delete call: each object lives for one picture, in the
// query's context, which stays current and outlives it.
class Name {
public:
    using Delete = void (*)(GLuint);
    explicit Name(Delete destroy) : destroy_(destroy) {}
    Name(Name&& other) noexcept : id(std::exchange(other.id, 0)), destroy_(other.destroy_) {}
    Name& operator=(Name&&) = delete;
    ~Name()
    {
        if (id != 0) destroy_(id);
    }
    GLuint id = 0;

private:
    Delete destroy_;
};

Name buffer()
{
    Name n([](GLuint id) { glDeleteBuffers(1, &id); });
    glCreateBuffers(1, &n.id);
    return n;
}
Name renderbuffer()
{
    Name n([](GLuint id) { glDeleteRenderbuffers(1, &id); });
    glCreateRenderbuffers(1, &n.id);
    return n;
}
Name framebuffer()
{
    Name n([](GLuint id) { glDeleteFramebuffers(1, &id); });
    glCreateFramebuffers(1, &n.id);
    return n;
}
Name vertex_array()
{
    Name n([](GLuint id) { glDeleteVertexArrays(1, &id); });
    glCreateVertexArrays(1, &n.id);
    return n;
}

void check_gl(const char* what)
{
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        char code[16];
        std::snprintf(code, sizeof code, "0x%04x", e);
        throw abcd::Error(std::string("picture: OpenGL error ") + code + " while " + what);
    }
}

// Shading scales the colour by kAmbient..1 and nothing else, so that hue
// and saturation stay the palette's; the light comes from the camera, a
// little above and to the left, and lights both sides (meshes need not be
// closed or consistently wound).
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 colour;
uniform mat4 mvp;
uniform mat3 to_view;
uniform float ambient;  // 1: unlit
out vec3 shaded;
void main()
{
    gl_Position = mvp * vec4(position, 1.0);
    vec3 n = to_view * normal;
    float lambert = length(n) > 0.0 ? abs(dot(normalize(n), normalize(vec3(-0.3, 0.5, 1.0)))) : 0.0;
    shaded = colour * (ambient + (1.0 - ambient) * lambert);
}
)";
constexpr const char* kFragmentShader = R"(#version 450 core
in vec3 shaded;
out vec4 colour;
void main() { colour = vec4(shaded, 1.0); }
)";

GLuint compile(GLenum stage, const char* source)
{
    const GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        char log[1024] = "";
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        glDeleteShader(shader);
        throw abcd::Error(std::string("picture: shader does not compile: ") + log);
    }
    return shader;
}

Name program()
{
    Name p([](GLuint id) { glDeleteProgram(id); });
    p.id = glCreateProgram();
    for (const auto& [stage, source] :
         {std::pair{GL_VERTEX_SHADER, kVertexShader}, {GL_FRAGMENT_SHADER, kFragmentShader}}) {
        const GLuint shader = compile(stage, source);
        glAttachShader(p.id, shader);
        glDeleteShader(shader);  // flagged only: it goes with the program
    }
    glLinkProgram(p.id);
    GLint ok = GL_FALSE;
    glGetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        char log[1024] = "";
        glGetProgramInfoLog(p.id, sizeof log, nullptr, log);
        throw abcd::Error(std::string("picture: shaders do not link: ") + log);
    }
    return p;
}

// The picture's geometry, moved and scaled so that what it frames is the
// unit sphere at the origin: floats keep their precision whatever the
// world coordinates (up to abcd::kMaxCoordinate).
struct Geometry {
    std::vector<Vertex> triangles;
    std::vector<std::pair<glm::dvec3, glm::dvec3>> segments;
    double reach = 1.0;  // from the origin to the farthest vertex
};

Geometry geometry(std::span<const Object> objects, std::span<const abcd::Segment> segments, bool frame_contact)
{
    Box all, contact;
    for (const Object& o : objects)
        for (std::size_t t = 0; t < o.mesh.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 p = world(o.pose, o.mesh.positions[o.mesh.triangles[t][k]]);
                all.add(p);
                if (o.hit[t]) contact.add(p);
            }
    // The contact with some of the meshes around it: at least half of
    // everything's extent, so that a small contact is seen on its objects.
    glm::dvec3 centre = all.centre();
    double radius = all.radius();
    if (frame_contact && !contact.empty()) {
        centre = contact.centre();
        radius = std::max(contact.radius(), all.radius() * 0.5);
    }
    if (!(radius > 0.0)) radius = 1.0;  // one point: any scale shows it
    Geometry g;
    const auto place = [&](const glm::dvec3& p) { return (p - centre) / radius; };
    for (const Object& o : objects) {
        for (std::size_t t = 0; t < o.mesh.triangles.size(); ++t) {
            glm::dvec3 p[3];
            for (int k = 0; k < 3; ++k) p[k] = place(world(o.pose, o.mesh.positions[o.mesh.triangles[t][k]]));
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double length = glm::length(n);
            const glm::vec3 normal = length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f);
            const glm::vec3 colour = o.hit[t] ? o.highlight : o.base;
            for (const glm::dvec3& q : p) {
                g.triangles.push_back({glm::vec3(q), normal, colour});
                g.reach = std::max(g.reach, glm::length(q));
            }
        }
    }
    for (const abcd::Segment& s : segments) g.segments.emplace_back(place(s.a), place(s.b));
    return g;
}

struct Camera {
    glm::dmat4 view, projection;
};

// From azimuth and elevation (degrees, y up) at the distance where the unit
// sphere fills the narrower side of the image.
Camera camera(double azimuth, double elevation, int width, int height, double reach)
{
    const double az = glm::radians(azimuth), el = glm::radians(elevation);
    const glm::dvec3 from(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    const double fovy = glm::radians(30.0), aspect = static_cast<double>(width) / height;
    const double fovx = 2.0 * std::atan(std::tan(fovy / 2.0) * aspect);
    const double distance = 1.0 / std::sin(std::min(fovx, fovy) / 2.0);
    // Straight down or up, y cannot be up: the image's up is then -z or +z.
    const glm::dvec3 up =
        std::abs(elevation) > 89.0 ? glm::dvec3(0.0, 0.0, elevation > 0 ? -1.0 : 1.0) : glm::dvec3(0.0, 1.0, 0.0);
    const double far = distance + reach, near = std::max(far * 1e-3, distance - reach);
    return {glm::lookAt(from * distance, glm::dvec3(0.0), up), glm::perspective(fovy, aspect, near, far)};
}

// The segments as quads of constant width in pixels (core profile GL
// guarantees no line wider than one pixel), in normalized device coordinates.
std::vector<Vertex> segment_quads(const Geometry& g, const Camera& c, int width, int height)
{
    const glm::dmat4 mvp = c.projection * c.view;
    const glm::dvec2 half_width = glm::dvec2(std::max(1.0, width / 700.0)) / glm::dvec2(width, height) * 2.0;
    std::vector<Vertex> quads;
    for (const auto& [a, b] : g.segments) {
        const glm::dvec4 ca = mvp * glm::dvec4(a, 1.0), cb = mvp * glm::dvec4(b, 1.0);
        if (ca.w <= 0.0 || cb.w <= 0.0) continue;  // behind the camera
        const glm::dvec3 na = glm::dvec3(ca) / ca.w, nb = glm::dvec3(cb) / cb.w;
        glm::dvec2 along = (glm::dvec2(nb) - glm::dvec2(na)) * glm::dvec2(width, height);
        // A point (or a segment seen end on) becomes a square dot.
        along = glm::length(along) > 0.0 ? glm::normalize(along) : glm::dvec2(1.0, 0.0);
        const glm::dvec3 side(glm::dvec2(-along.y, along.x) * half_width, 0.0);
        const glm::dvec3 ahead(along * half_width, 0.0);
        const glm::dvec3 corners[4] = {na - ahead - side, na - ahead + side, nb + ahead + side, nb + ahead - side};
        for (const int k : {0, 1, 2, 0, 2, 3})
            quads.push_back({glm::vec3(corners[k]), glm::vec3(0.0f), palette::kSegment});
    }
    return quads;
}

// Renders into its own framebuffer and reads the pixels back (RGB, rows
// bottom-up as GL gives them). `samples` 0: no multisampling (the probes,
// whose pixels must hold the palette's colours exactly).
class Renderer {
public:
    Renderer(const Geometry& g) : geometry_(g)
    {
        // What the query left is not the picture's (bounded: a lost context repeats its error).
        for (int k = 0; k < 16 && glGetError() != GL_NO_ERROR; ++k) {}
        glNamedBufferData(triangles_.id, static_cast<GLsizeiptr>(g.triangles.size() * sizeof(Vertex)),
                          g.triangles.data(), GL_STATIC_DRAW);
        glVertexArrayVertexBuffer(array_.id, 0, triangles_.id, 0, sizeof(Vertex));
        const GLuint offsets[3] = {offsetof(Vertex, position), offsetof(Vertex, normal), offsetof(Vertex, colour)};
        for (GLuint a = 0; a < 3; ++a) {
            glEnableVertexArrayAttrib(array_.id, a);
            glVertexArrayAttribFormat(array_.id, a, 3, GL_FLOAT, GL_FALSE, offsets[a]);
            glVertexArrayAttribBinding(array_.id, a, 0);
        }
        check_gl("uploading the meshes");
    }

    std::vector<std::uint8_t> render(const Camera& c, int width, int height, int samples, bool lit, bool lines)
    {
        const Name colour = renderbuffer(), depth = renderbuffer(), target = framebuffer();
        glNamedRenderbufferStorageMultisample(colour.id, samples, GL_RGBA8, width, height);
        glNamedRenderbufferStorageMultisample(depth.id, samples, GL_DEPTH_COMPONENT24, width, height);
        glNamedFramebufferRenderbuffer(target.id, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.id);
        glNamedFramebufferRenderbuffer(target.id, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id);
        complete(target.id);
        glBindFramebuffer(GL_FRAMEBUFFER, target.id);
        glViewport(0, 0, width, height);
        // Every state the drawing depends on, whatever the query left set.
        for (const GLenum cap : {GL_STENCIL_TEST, GL_SCISSOR_TEST, GL_CULL_FACE, GL_BLEND, GL_RASTERIZER_DISCARD})
            glDisable(cap);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_MULTISAMPLE);
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_TRUE);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        const glm::vec4 background(palette::kBackground, 1.0f);
        const float far_depth = 1.0f;
        glClearNamedFramebufferfv(target.id, GL_COLOR, 0, glm::value_ptr(background));
        glClearNamedFramebufferfv(target.id, GL_DEPTH, 0, &far_depth);
        glUseProgram(program_.id);
        glBindVertexArray(array_.id);
        const glm::mat4 mvp(c.projection * c.view);
        const glm::mat3 to_view(glm::dmat3(c.view));
        glUniformMatrix4fv(glGetUniformLocation(program_.id, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
        glUniformMatrix3fv(glGetUniformLocation(program_.id, "to_view"), 1, GL_FALSE, glm::value_ptr(to_view));
        glUniform1f(glGetUniformLocation(program_.id, "ambient"), lit ? palette::kAmbient : 1.0f);
        // The surfaces a little back, so that segments on them win the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(2.0f, 2.0f);
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(geometry_.triangles.size()));
        glDisable(GL_POLYGON_OFFSET_FILL);
        const std::vector<Vertex> quads = lines ? segment_quads(geometry_, c, width, height) : std::vector<Vertex>();
        const Name quad_buffer = buffer();
        if (!quads.empty()) {
            glNamedBufferData(quad_buffer.id, static_cast<GLsizeiptr>(quads.size() * sizeof(Vertex)), quads.data(),
                              GL_STREAM_DRAW);
            glVertexArrayVertexBuffer(array_.id, 0, quad_buffer.id, 0, sizeof(Vertex));
            const glm::mat4 identity(1.0f);
            glUniformMatrix4fv(glGetUniformLocation(program_.id, "mvp"), 1, GL_FALSE, glm::value_ptr(identity));
            glUniform1f(glGetUniformLocation(program_.id, "ambient"), 1.0f);
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size()));
            glVertexArrayVertexBuffer(array_.id, 0, triangles_.id, 0, sizeof(Vertex));
        }
        GLuint read = target.id;
        const Name resolved_colour = renderbuffer(), resolved = framebuffer();
        if (samples > 0) {
            glNamedRenderbufferStorage(resolved_colour.id, GL_RGBA8, width, height);
            glNamedFramebufferRenderbuffer(resolved.id, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolved_colour.id);
            complete(resolved.id);
            glBlitNamedFramebuffer(target.id, resolved.id, 0, 0, width, height, 0, 0, width, height,
                                   GL_COLOR_BUFFER_BIT, GL_NEAREST);
            read = resolved.id;
        }
        std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 3);
        glBindFramebuffer(GL_FRAMEBUFFER, read);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
        glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glBindVertexArray(0);
        glUseProgram(0);
        check_gl("rendering the picture");
        return pixels;
    }

private:
    static void complete(GLuint fbo)
    {
        if (const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
            status != GL_FRAMEBUFFER_COMPLETE) {
            char code[16];
            std::snprintf(code, sizeof code, "0x%04x", status);
            throw abcd::Error(std::string("picture: framebuffer incomplete (") + code + ")");
        }
    }

    const Geometry& geometry_;
    Name program_ = program();
    Name triangles_ = buffer();
    Name array_ = vertex_array();
};

std::array<std::uint8_t, 3> unorm8(const glm::vec3& c)
{
    return {static_cast<std::uint8_t>(std::lround(c.r * 255.0f)), static_cast<std::uint8_t>(std::lround(c.g * 255.0f)),
            static_cast<std::uint8_t>(std::lround(c.b * 255.0f))};
}

// Pixels of one of the highlight colours, unlit: what a view shows of the contact.
std::size_t highlight_pixels(const std::vector<std::uint8_t>& pixels, std::span<const Object> objects)
{
    std::vector<std::array<std::uint8_t, 3>> wanted;
    for (const Object& o : objects) wanted.push_back(unorm8(o.highlight));
    std::size_t count = 0;
    for (std::size_t i = 0; i + 2 < pixels.size(); i += 3)
        for (const auto& w : wanted)
            if (std::abs(pixels[i] - w[0]) <= 1 && std::abs(pixels[i + 1] - w[1]) <= 1 &&
                std::abs(pixels[i + 2] - w[2]) <= 1) {
                ++count;
                break;
            }
    return count;
}

void write_png(const std::vector<std::uint8_t>& pixels, int width, int height, const std::string& path)
{
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) throw abcd::InputError("cannot write picture '" + path + "': " + std::strerror(errno));
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = PNG_FORMAT_RGB;
    // GL's rows run bottom-up: a negative stride has libpng write them top-down.
    const bool written = png_image_write_to_stdio(&image, file, 0, pixels.data(), -width * 3, nullptr) != 0;
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed)
        throw abcd::InputError("cannot write picture '" + path +
                               "': " + (!written ? std::string(image.message) : std::string(std::strerror(errno))));
}

}  // namespace

View write_picture(std::span<const Object> objects, std::span<const abcd::Segment> segments, const View& view,
                   bool frame_contact, const std::string& path)
{
    const Geometry g = geometry(objects, segments, frame_contact);
    Renderer renderer(g);
    View used = view;
    if (!used.azimuth) {
        // Small unlit probes from around the contact and above it (y-up
        // meshes look natural from there): the one that sees the most
        // highlighted surface, the first on a tie; 30,25 when nothing collides.
        used.azimuth = 30.0;
        used.elevation = 25.0;
        const bool any = std::any_of(objects.begin(), objects.end(), [](const Object& o) {
            return std::find(o.hit.begin(), o.hit.end(), true) != o.hit.end();
        });
        const int probe_w = 160, probe_h = std::max(16, 160 * view.height / view.width);
        std::size_t best = 0;
        for (const double elevation : {25.0, 60.0})
            for (int k = 0; any && k < 8; ++k) {
                const double azimuth = 30.0 + 45.0 * k;
                const std::size_t seen =
                    highlight_pixels(renderer.render(camera(azimuth, elevation, probe_w, probe_h, g.reach), probe_w,
                                                     probe_h, 0, false, false),
                                     objects);
                if (seen > best) best = seen, used.azimuth = azimuth, used.elevation = elevation;
            }
    }
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const Camera c = camera(*used.azimuth, *used.elevation, view.width, view.height, g.reach);
    write_png(renderer.render(c, view.width, view.height, std::min(4, max_samples), true, true), view.width,
              view.height, path);
    return used;
}

void write_pair_outputs(const PictureArguments& args, const View& view, abcd::MeshView a, abcd::MeshView b,
                        const abcd::Pose& pose_b, const abcd::Result& result, bool self)
{
    if (args.picture.empty() && args.export_path.empty()) return;
    std::vector<Object> objects;
    objects.push_back(
        {a, abcd::Pose(1.0), std::vector<bool>(a.triangles.size()), palette::kBaseA, palette::kHighlightA});
    if (!self)
        objects.push_back({b, pose_b, std::vector<bool>(b.triangles.size()), palette::kBaseB, palette::kHighlightB});
    Object& second = objects.back();  // A itself for --self: both triangles of a pair are A's
    for (const abcd::TrianglePair& p : result.pairs) {
        objects.front().hit[p.a] = true;
        second.hit[p.b] = true;
    }
    if (!args.picture.empty()) {
        const View used = write_picture(objects, result.segments, view, true, args.picture);
        std::fprintf(stderr, "collide: wrote %s (%dx%d, --picture-view %g,%g)\n", args.picture.c_str(), used.width,
                     used.height, *used.azimuth, *used.elevation);
    }
    if (!args.export_path.empty()) write_export(objects, args.export_path);
}

void make_picture_dir(const std::string& dir)
{
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error || !std::filesystem::is_directory(dir))
        throw abcd::InputError("--picture-dir '" + dir +
                               "': " + (error ? error.message() : std::string("not a directory")));
}

void write_frame_picture(const std::string& dir, int f, const View& view, std::span<const abcd::SceneObject> objects,
                         const abcd::Frame& frame)
{
    std::vector<Object> drawn;
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const bool even = i % 2 == 0;  // neighbours in scene order tell apart
        drawn.push_back({objects[i].mesh, objects[i].pose, std::vector<bool>(objects[i].mesh.triangles.size()),
                         even ? palette::kBaseA : palette::kBaseB, even ? palette::kHighlightA : palette::kHighlightB});
    }
    std::vector<abcd::Segment> segments;
    for (const abcd::ObjectResult& c : frame.collisions) {
        for (const abcd::TrianglePair& p : c.result.pairs) {
            drawn[c.a].hit[p.a] = true;
            drawn[c.b].hit[p.b] = true;
        }
        segments.insert(segments.end(), c.result.segments.begin(), c.result.segments.end());
    }
    View fixed = view;
    if (!fixed.azimuth) fixed.azimuth = 30.0, fixed.elevation = 25.0;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    write_picture(drawn, segments, fixed, false, (std::filesystem::path(dir) / name).string());
}

}  // namespace collide
