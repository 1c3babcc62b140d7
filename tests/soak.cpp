// abcd-soak: one World over many frames of a deforming scene. Prints
// "frame,rss_kib,gl_objects" every `--every` frames and fails (exit 1) if the
// resident memory grows by more than --max-growth-kib after frame 100, if the
// live GL objects change after frame 100, or if a sampled frame's pairs differ
// from a fresh World's at that frame.
//   abcd-soak SCENE [--frames N] [--every K] [--max-growth-kib M]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <unistd.h>

#include <epoxy/gl.h>

#include "abcd/context.hpp"
#include "abcd/error.hpp"
#include "abcd/scene.hpp"
#include "abcd/world.hpp"

namespace {

// Under AddressSanitizer the resident size counts shadow memory for every
// address range ever used (it stays resident after a free), so it measures
// allocation churn, not what is live: that build prints it without a bound,
// and LeakSanitizer checks for leaks there instead.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kBoundRss = false;
#else
constexpr bool kBoundRss = true;
#endif

long rss_kib()
{
    std::ifstream statm("/proc/self/statm");
    long size = 0, resident = 0;
    statm >> size >> resident;
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// Every name the context knows, of every kind the library makes: names are
// small integers handed out in order, so a leak shows as a growing count.
int gl_objects()
{
    int live = 0;
    for (GLuint id = 1; id < 4096; ++id)
        live += (glIsBuffer(id) ? 1 : 0) + (glIsTexture(id) ? 1 : 0) + (glIsFramebuffer(id) ? 1 : 0) +
                (glIsVertexArray(id) ? 1 : 0) + (glIsQuery(id) ? 1 : 0) + (glIsProgram(id) ? 1 : 0);
    return live;
}

bool same_pairs(const abcd::Frame& x, const abcd::Frame& y)
{
    if (x.collisions.size() != y.collisions.size()) return false;
    for (std::size_t k = 0; k < x.collisions.size(); ++k) {
        const auto &p = x.collisions[k], &q = y.collisions[k];
        if (p.a != q.a || p.b != q.b || p.result.pairs.size() != q.result.pairs.size()) return false;
        for (std::size_t i = 0; i < p.result.pairs.size(); ++i)
            if (p.result.pairs[i].a != q.result.pairs[i].a || p.result.pairs[i].b != q.result.pairs[i].b) return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: abcd-soak SCENE [--frames N] [--every K] [--max-growth-kib M]\n");
        return 2;
    }
    int frames = 10000, every = 100;
    long max_growth = 8 * 1024;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string flag = argv[i];
        const long value = std::atol(argv[i + 1]);
        if (flag == "--frames")
            frames = static_cast<int>(value);
        else if (flag == "--every")
            every = static_cast<int>(value);
        else if (flag == "--max-growth-kib")
            max_growth = value;
        else {
            std::fprintf(stderr, "abcd-soak: unknown option %s\n", flag.c_str());
            return 2;
        }
    }
    try {
        abcd::Context context = abcd::Context::create();
        abcd::Scene scene = abcd::Scene::load(argv[1]);
        abcd::World world(context);
        long rss_100 = 0;
        int objects_100 = 0, failures = 0;
        std::map<int, abcd::Frame> sampled;
        std::printf("frame,rss_kib,gl_objects\n");
        for (int f = 0; f < frames; ++f) {
            scene.apply(f, world);
            const abcd::Frame frame = world.collide();
            if (f % every == 0 || f == frames - 1 || f == 100) {
                const long rss = rss_kib();
                const int objects = gl_objects();
                std::printf("%d,%ld,%d\n", f, rss, objects);
                std::fflush(stdout);
                if (f == 100) {
                    rss_100 = rss;
                    objects_100 = objects;
                } else if (f > 100) {
                    if (kBoundRss && rss - rss_100 > max_growth) {
                        std::fprintf(stderr, "abcd-soak: frame %d: resident memory grew by %ld KiB since frame 100\n",
                                     f, rss - rss_100);
                        ++failures;
                    }
                    if (objects != objects_100) {
                        std::fprintf(stderr, "abcd-soak: frame %d: %d GL objects live, %d at frame 100\n", f, objects,
                                     objects_100);
                        ++failures;
                    }
                }
            }
            if (f % (every * 5) == 0 && f > 0) sampled.emplace(f, frame);
            if (failures > 0) return 1;
        }
        // Sampled frames against a World built fresh at that frame, after the
        // soak: a fresh World's shaders and buffers are not the soak's memory.
        for (const auto& [f, frame] : sampled) {
            abcd::Scene fresh_scene = abcd::Scene::load(argv[1]);
            abcd::World fresh(context);
            fresh_scene.apply(f, fresh);
            if (!same_pairs(frame, fresh.collide())) {
                std::fprintf(stderr, "abcd-soak: frame %d: pairs differ from a fresh World's\n", f);
                return 1;
            }
        }
        std::fprintf(stderr, "abcd-soak: %d frames, %zu sampled frames equal to a fresh World's\n", frames,
                     sampled.size());
        return 0;
    } catch (const abcd::Error& e) {
        std::fprintf(stderr, "abcd-soak: %s\n", e.what());
        return 2;
    }
}
