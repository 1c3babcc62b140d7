// abcd::draw: the picture renderer (docs/pictures.md). It renders through
// the query's own context into framebuffers it makes and frees, and reads
// the pixels back; an adopted context's GL state is given back as found.
#include "abcd/picture.hpp"

#include <epoxy/gl.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include "abcd/error.hpp"
#include "gl/context_binding.hpp"
#include "gl/gl.hpp"
#include "gl/gl_state.hpp"
#include "message.hpp"
#include "picture/picture_render.hpp"
#include "pipeline/posed_mesh.hpp"

namespace abcd {

void PictureOptions::validate() const
{
    const auto side = [](const char* name, int value) {
        if (value < 16 || value > 8192)
            throw InputError(std::string("picture option ") + name + "=" + std::to_string(value) +
                             " is outside 16..8192");
    };
    side("width", width);
    side("height", height);
    if (azimuth.has_value() != elevation.has_value())
        throw InputError("picture options azimuth and elevation: set both or neither");
    if (azimuth && !std::isfinite(*azimuth))
        throw InputError("picture option azimuth=" + detail::number(*azimuth) + " is not finite");
    if (elevation && !(std::abs(*elevation) <= 90.0))
        throw InputError("picture option elevation=" + detail::number(*elevation) + " is outside -90..90");
}

namespace {

using namespace detail;

struct Bounds {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
    void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    bool empty() const { return lo.x > hi.x; }
    glm::dvec3 centre() const { return (lo + hi) * 0.5; }
    double radius() const { return glm::length(hi - lo) * 0.5; }
};

// One vertex of the picture: unshared, so that each face carries its own
// normal and colour (flat shading without a geometry shader).
struct Vertex {
    glm::vec3 position, normal, colour;
};

// The picture's geometry, moved and scaled so that what it frames is the
// unit sphere at the origin: floats keep their precision whatever the
// world coordinates (up to abcd::kMaxCoordinate).
struct Geometry {
    std::vector<Vertex> triangles;
    std::vector<std::pair<glm::dvec3, glm::dvec3>> segments;
    double reach = 1.0;  // from the origin to the farthest vertex
    bool highlighted = false;
};

Geometry geometry(std::span<const PictureObject> objects, std::span<const Segment> segments, bool frame_contact)
{
    std::vector<PosedMesh> posed;
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const PictureObject& o = objects[i];
        const std::string name = "picture object " + std::to_string(i);
        validate(o.mesh, name);
        if (!o.hit.empty() && o.hit.size() != o.mesh.triangles.size())
            throw InputError(name + ": hit has " + std::to_string(o.hit.size()) + " entries for " +
                             std::to_string(o.mesh.triangles.size()) + " triangles");
        if (!o.shade.empty() && o.shade.size() != o.mesh.positions.size())
            throw InputError(name + ": shade has " + std::to_string(o.shade.size()) + " entries for " +
                             std::to_string(o.mesh.positions.size()) + " vertices");
        for (std::size_t v = 0; v < o.shade.size(); ++v)
            if (!(o.shade[v] >= 0.0f && o.shade[v] <= 1.0f))
                throw InputError(name + ": shade of vertex " + std::to_string(v) + " is " +
                                 detail::float_text(o.shade[v]) + ", not from 0 to 1");
        posed.emplace_back(o.mesh, o.pose, name);
    }
    const auto hit = [&](std::size_t i, std::size_t t) {
        const PictureObject& o = objects[i];
        if (o.shade.empty()) return !o.hit.empty() && o.hit[t];
        const glm::uvec3& corners = posed[i].triangles.span()[t];
        return o.shade[corners.x] > 0.0f || o.shade[corners.y] > 0.0f || o.shade[corners.z] > 0.0f;
    };
    Bounds all, contact;
    for (std::size_t i = 0; i < posed.size(); ++i)
        for (std::size_t t = 0; t < posed[i].triangles.span().size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3& p = posed[i].world[posed[i].triangles.span()[t][k]];
                all.add(p);
                if (hit(i, t)) contact.add(p);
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
    g.highlighted = !contact.empty();
    const auto place = [&](const glm::dvec3& p) { return (p - centre) / radius; };
    for (std::size_t i = 0; i < posed.size(); ++i) {
        const std::span<const glm::uvec3> triangles = posed[i].triangles.span();
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            glm::dvec3 p[3];
            for (int k = 0; k < 3; ++k) p[k] = place(posed[i].world[triangles[t][k]]);
            const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
            const double length = glm::length(n);
            const glm::vec3 normal = length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f);
            const PictureObject& o = objects[i];
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 colour = !o.shade.empty() ? glm::mix(o.base, o.highlight, o.shade[triangles[t][k]])
                                         : hit(i, t)      ? o.highlight
                                                          : o.base;
                g.triangles.push_back({glm::vec3(p[k]), normal, colour});
                g.reach = std::max(g.reach, glm::length(p[k]));
            }
        }
    }
    for (const Segment& s : segments) {
        for (const glm::dvec3& p : {s.a, s.b})
            if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate &&
                  std::abs(p.z) <= kMaxCoordinate))
                throw InputError("picture: a segment's end is not within +-1e18");
        g.segments.emplace_back(place(s.a), place(s.b));
    }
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

Texture target_texture(int samples, GLenum format, int width, int height, std::string_view label)
{
    Texture t = make_texture(samples > 0 ? GL_TEXTURE_2D_MULTISAMPLE : GL_TEXTURE_2D, label);
    if (samples > 0)
        glTextureStorage2DMultisample(t.id(), samples, format, width, height, GL_TRUE);
    else
        glTextureStorage2D(t.id(), 1, format, width, height);
    return t;
}

// Renders into its own framebuffer and reads the pixels back (RGBA, rows
// bottom-up as GL gives them). `samples` 0: no multisampling (the probes,
// whose pixels must hold the palette's colours exactly).
class Renderer {
public:
    explicit Renderer(const Geometry& g) : geometry_(g)
    {
        glNamedBufferData(triangles_.id(), static_cast<GLsizeiptr>(g.triangles.size() * sizeof(Vertex)),
                          g.triangles.data(), GL_STATIC_DRAW);
        glVertexArrayVertexBuffer(array_.id(), 0, triangles_.id(), 0, sizeof(Vertex));
        const GLuint offsets[3] = {offsetof(Vertex, position), offsetof(Vertex, normal), offsetof(Vertex, colour)};
        for (GLuint a = 0; a < 3; ++a) {
            glEnableVertexArrayAttrib(array_.id(), a);
            glVertexArrayAttribFormat(array_.id(), a, 3, GL_FLOAT, GL_FALSE, offsets[a]);
            glVertexArrayAttribBinding(array_.id(), a, 0);
        }
        check_errors("picture: uploading the meshes");
    }

    std::vector<std::uint8_t> render(const Camera& c, int width, int height, int samples, bool lit, bool lines)
    {
        set_stage_defaults();
        const Texture colour = target_texture(samples, GL_RGBA8, width, height, "abcd picture colour");
        const Texture depth = target_texture(samples, GL_DEPTH_COMPONENT24, width, height, "abcd picture depth");
        const Framebuffer target = make_framebuffer("abcd picture");
        glNamedFramebufferTexture(target.id(), GL_COLOR_ATTACHMENT0, colour.id(), 0);
        glNamedFramebufferTexture(target.id(), GL_DEPTH_ATTACHMENT, depth.id(), 0);
        check_framebuffer(target.id(), "picture");
        glBindFramebuffer(GL_FRAMEBUFFER, target.id());
        glViewport(0, 0, width, height);
        for (const GLenum cap : {GL_SCISSOR_TEST, GL_CULL_FACE, GL_BLEND}) glDisable(cap);
        glEnable(GL_DEPTH_TEST);
        glEnable(GL_MULTISAMPLE);
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_TRUE);
        const glm::vec4 background(palette::kBackground, 1.0f);
        const float far_depth = 1.0f;
        glClearNamedFramebufferfv(target.id(), GL_COLOR, 0, glm::value_ptr(background));
        glClearNamedFramebufferfv(target.id(), GL_DEPTH, 0, &far_depth);
        const GLuint program = program_.id();
        glUseProgram(program);
        glBindVertexArray(array_.id());
        const glm::mat4 mvp(c.projection * c.view);
        const glm::mat3 to_view(glm::dmat3(c.view));
        glUniformMatrix4fv(uniform(program, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
        glUniformMatrix3fv(uniform(program, "to_view"), 1, GL_FALSE, glm::value_ptr(to_view));
        glUniform1f(uniform(program, "ambient"), lit ? palette::kAmbient : 1.0f);
        // The surfaces a little back, so that segments on them win the depth test.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(2.0f, 2.0f);
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(geometry_.triangles.size()));
        glDisable(GL_POLYGON_OFFSET_FILL);
        const std::vector<Vertex> quads = lines ? segment_quads(geometry_, c, width, height) : std::vector<Vertex>();
        const Buffer quad_buffer = make_buffer("abcd picture segments");
        if (!quads.empty()) {
            glNamedBufferData(quad_buffer.id(), static_cast<GLsizeiptr>(quads.size() * sizeof(Vertex)), quads.data(),
                              GL_STREAM_DRAW);
            glVertexArrayVertexBuffer(array_.id(), 0, quad_buffer.id(), 0, sizeof(Vertex));
            const glm::mat4 identity(1.0f);
            glUniformMatrix4fv(uniform(program, "mvp"), 1, GL_FALSE, glm::value_ptr(identity));
            glUniform1f(uniform(program, "ambient"), 1.0f);
            glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size()));
            glVertexArrayVertexBuffer(array_.id(), 0, triangles_.id(), 0, sizeof(Vertex));
        }
        GLuint read = target.id();
        const Texture resolved_colour =
            samples > 0 ? target_texture(0, GL_RGBA8, width, height, "abcd picture resolved") : Texture();
        const Framebuffer resolved = samples > 0 ? make_framebuffer("abcd picture resolved") : Framebuffer();
        if (samples > 0) {
            glNamedFramebufferTexture(resolved.id(), GL_COLOR_ATTACHMENT0, resolved_colour.id(), 0);
            check_framebuffer(resolved.id(), "picture resolve");
            glBlitNamedFramebuffer(target.id(), resolved.id(), 0, 0, width, height, 0, 0, width, height,
                                   GL_COLOR_BUFFER_BIT, GL_NEAREST);
            read = resolved.id();
        }
        std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * 4);
        glBindFramebuffer(GL_FRAMEBUFFER, read);
        glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
        check_errors("picture: rendering");
        return pixels;
    }

private:
    const Geometry& geometry_;
    Program program_ = link_program("abcd picture", {"picture.vert", "picture.frag"});
    Buffer triangles_ = make_buffer("abcd picture triangles");
    VertexArray array_ = make_vertex_array("abcd picture");
};

std::array<std::uint8_t, 3> unorm8(const glm::vec3& c)
{
    return {static_cast<std::uint8_t>(std::lround(c.r * 255.0f)), static_cast<std::uint8_t>(std::lround(c.g * 255.0f)),
            static_cast<std::uint8_t>(std::lround(c.b * 255.0f))};
}

// Pixels of neither the background nor a base colour, unlit: what a view
// shows of the contact (the highlights, or shades towards them).
std::size_t highlight_pixels(const std::vector<std::uint8_t>& pixels, std::span<const PictureObject> objects)
{
    std::vector<std::array<std::uint8_t, 3>> plain{unorm8(palette::kBackground)};
    for (const PictureObject& o : objects) plain.push_back(unorm8(o.base));
    std::size_t count = 0;
    for (std::size_t i = 0; i + 3 < pixels.size(); i += 4) {
        bool contact = true;
        for (const auto& w : plain)
            if (std::abs(pixels[i] - w[0]) <= 1 && std::abs(pixels[i + 1] - w[1]) <= 1 &&
                std::abs(pixels[i + 2] - w[2]) <= 1) {
                contact = false;
                break;
            }
        count += contact ? 1 : 0;
    }
    return count;
}

std::vector<bool> hits(std::size_t triangles, std::span<const TrianglePair> pairs, bool first)
{
    std::vector<bool> hit(triangles);
    for (const TrianglePair& p : pairs) {
        const std::uint32_t t = first ? p.a : p.b;
        if (t >= triangles)
            throw InputError("picture: the result's pair (" + std::to_string(p.a) + ", " + std::to_string(p.b) +
                             ") names a triangle the mesh lacks");
        hit[t] = true;
    }
    return hit;
}

}  // namespace

Image detail::draw_on_current(const ContextBinding& context, std::span<const PictureObject> objects,
                              std::span<const Segment> segments, const PictureOptions& options)
{
    options.validate();
    const Geometry g = geometry(objects, segments, options.frame_contact);
    const CallerStateGuard caller_state(context);
    Renderer renderer(g);
    Image image;
    image.width = options.width;
    image.height = options.height;
    image.azimuth = options.azimuth.value_or(30.0);
    image.elevation = options.elevation.value_or(25.0);
    if (!options.azimuth && g.highlighted) {
        // Small unlit probes from around the contact and above it (y-up
        // meshes look natural from there): the one that sees the most
        // highlighted surface, the first on a tie.
        const int probe_w = 160, probe_h = std::max(16, 160 * options.height / options.width);
        std::size_t best = 0;
        for (const double elevation : {25.0, 60.0})
            for (int k = 0; k < 8; ++k) {
                const double azimuth = 30.0 + 45.0 * k;
                const std::size_t seen =
                    highlight_pixels(renderer.render(camera(azimuth, elevation, probe_w, probe_h, g.reach), probe_w,
                                                     probe_h, 0, false, false),
                                     objects);
                if (seen > best) best = seen, image.azimuth = azimuth, image.elevation = elevation;
            }
    }
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const Camera c = camera(image.azimuth, image.elevation, image.width, image.height, g.reach);
    const std::vector<std::uint8_t> bottom_up =
        renderer.render(c, image.width, image.height, std::min(4, max_samples), true, true);
    // GL's rows run bottom-up; an Image's top-down.
    const std::size_t row = std::size_t(image.width) * 4;
    image.rgba.resize(bottom_up.size());
    for (int y = 0; y < image.height; ++y)
        std::memcpy(image.rgba.data() + std::size_t(y) * row,
                    bottom_up.data() + std::size_t(image.height - 1 - y) * row, row);
    return image;
}

Image draw(const Context& context, std::span<const PictureObject> objects, std::span<const Segment> segments,
           const PictureOptions& options)
{
    const ContextBinding binding(context, "abcd::draw");
    return draw_on_current(binding, objects, segments, options);
}

Image draw(const Context& context, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
           const Result& result, const PictureOptions& options)
{
    const PictureObject objects[2] = {
        {a, pose_a, hits(a.triangles.size(), result.pairs, true), palette::kBaseA, palette::kHighlightA, {}},
        {b, pose_b, hits(b.triangles.size(), result.pairs, false), palette::kBaseB, palette::kHighlightB, {}},
    };
    return draw(context, objects, result.segments, options);
}

Image draw(const Context& context, const MeshArrays& a, const Pose& pose_a, const MeshArrays& b, const Pose& pose_b,
           const VolumeResult& volume, const PictureOptions& options)
{
    if (volume.gradient_a.size() != a.positions.size() || volume.gradient_b.size() != b.positions.size())
        throw InputError(volume.gradient_a.empty() && volume.gradient_b.empty()
                             ? "picture: the volume result has no gradient (VolumeOptions::gradient)"
                             : "picture: the volume result's gradients do not match the meshes' vertices");
    double longest = 0.0;
    for (const auto* gradient : {&volume.gradient_a, &volume.gradient_b})
        for (const glm::dvec3& g : *gradient) longest = std::max(longest, glm::length(g));
    const auto shades = [&](const std::vector<glm::dvec3>& gradient) {
        std::vector<float> shade(gradient.size(), 0.0f);
        if (longest > 0.0)
            for (std::size_t v = 0; v < gradient.size(); ++v)
                shade[v] = static_cast<float>(std::min(1.0, glm::length(gradient[v]) / longest));
        return shade;
    };
    const PictureObject objects[2] = {
        {a, pose_a, {}, palette::kBaseA, palette::kHighlightA, shades(volume.gradient_a)},
        {b, pose_b, {}, palette::kBaseB, palette::kHighlightB, shades(volume.gradient_b)},
    };
    return draw(context, objects, {}, options);
}

Image draw_self(const Context& context, const MeshArrays& mesh, const Pose& pose, const Result& result,
                const PictureOptions& options)
{
    PictureObject object{
        mesh, pose, hits(mesh.triangles.size(), result.pairs, true), palette::kBaseA, palette::kHighlightA, {}};
    const std::vector<bool> second = hits(mesh.triangles.size(), result.pairs, false);
    for (std::size_t t = 0; t < second.size(); ++t)
        if (second[t]) object.hit[t] = true;
    return draw(context, {&object, 1}, result.segments, options);
}

void write_png(const Image& image, const std::string& path)
{
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
        throw InputError("cannot write picture '" + path + "': the image's " + std::to_string(image.rgba.size()) +
                         " bytes are not " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                         " RGBA pixels");
    std::vector<std::uint8_t> rgb(std::size_t(image.width) * image.height * 3);
    for (std::size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) std::memcpy(&rgb[j], &image.rgba[i], 3);
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) throw InputError("cannot write picture '" + path + "': " + std::strerror(errno));
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = PNG_FORMAT_RGB;
    const bool written = png_image_write_to_stdio(&png, file, 0, rgb.data(), image.width * 3, nullptr) != 0;
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed)
        throw InputError("cannot write picture '" + path +
                         "': " + (!written ? std::string(png.message) : std::string(std::strerror(errno))));
}

}  // namespace abcd
