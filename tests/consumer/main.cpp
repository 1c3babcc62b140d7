// A program that uses an installed (or embedded) abcd the way a user's does:
// two overlapping spheres must collide, two apart must not, and the headers
// must match the library that was linked. It includes only <abcd/abcd.hpp>.
#include <cstdio>
#include <cstring>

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
        const abcd::Mesh sphere = abcd::uv_sphere();
        const abcd::Pose near = abcd::translation({0.5, 0.0, 0.0}) * abcd::rotation(30.0, {0.0, 1.0, 0.0});
        const abcd::Pose far = abcd::translation({5.0, 0.0, 0.0});
        const abcd::Result touching = detector.collide(sphere, abcd::Pose(1.0), sphere, near);
        const abcd::Result apart = detector.collide(sphere, abcd::Pose(1.0), sphere, far);
        std::printf("consumer: abcd %s on %s: %zu pairs near, %zu apart\n", abcd::version(), context.renderer().c_str(),
                    touching.pairs.size(), apart.pairs.size());
        if (touching.pairs.empty() || !apart.pairs.empty()) return 1;
        // The library's exception types cross its boundary (their typeinfo is exported).
        abcd::Options bad;
        bad.resolution = -1;
        try {
            detector.collide(sphere, abcd::Pose(1.0), sphere, near, bad);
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
