// A program that uses an installed (or embedded) abcd the way a user's does:
// two overlapping boxes (caller arrays: the core library alone) must
// collide, two apart must not, and the headers must match the library that
// was linked; with abcd::io (ABCD_CONSUMER_IO), two of its spheres too. It
// includes only <abcd/abcd.hpp>.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include <abcd/abcd.hpp>  // the whole API, and nothing of GLM's extensions needed

int main()
{
    if (std::strcmp(abcd::version(), ABCD_VERSION_STRING) != 0) {
        std::fprintf(stderr, "consumer: headers %s, library %s\n", ABCD_VERSION_STRING, abcd::version());
        return 1;
    }
    try {
        abcd::Context context = abcd::Context::create();
        abcd::Detector detector(context);
        // The unit cube, outward-facing: the caller's arrays, viewed.
        const std::vector<float> corners = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
        const std::vector<std::uint32_t> faces = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                                  1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
        const abcd::MeshArrays box(abcd::PositionArray(corners.data(), 8), abcd::TriangleArray(faces.data(), 12));
        const abcd::Pose near = abcd::translation({0.5, 0.2, 0.1}) * abcd::rotation(30.0, {0.0, 1.0, 0.0});
        const abcd::Pose far = abcd::translation({5.0, 0.0, 0.0});
        const abcd::Result touching = detector.collide(box, abcd::Pose(1.0), box, near);
        const abcd::Result apart = detector.collide(box, abcd::Pose(1.0), box, far);
        std::printf("consumer: abcd %s on %s: boxes, %zu pairs near, %zu apart\n", abcd::version(),
                    context.renderer().c_str(), touching.pairs.size(), apart.pairs.size());
        if (touching.pairs.empty() || !apart.pairs.empty()) return 1;
#ifdef ABCD_CONSUMER_IO
        const abcd::Mesh sphere = abcd::uv_sphere();
        const abcd::Result spheres = detector.collide(sphere, abcd::Pose(1.0), sphere, near);
        std::printf("consumer: abcd::io's spheres, %zu pairs near\n", spheres.pairs.size());
        if (spheres.pairs.empty()) return 1;
#endif
        // The library's exception types cross its boundary (their typeinfo is exported).
        abcd::Options bad;
        bad.resolution = -1;
        try {
            detector.collide(box, abcd::Pose(1.0), box, near, bad);
            std::fprintf(stderr, "consumer: resolution -1 was accepted\n");
            return 1;
        } catch (const abcd::InputError& e) {
            std::printf("consumer: refused as it should be: %s\n", e.what());
        }
        return 0;
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "consumer: %s\n", e.what());
        return 1;
    }
}
