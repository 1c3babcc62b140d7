// The reference, timed like the others: CGAL's box intersection over the
// objects' world boxes, then tests/support/reference.hpp (the oracle every test of
// abcd is measured against) on each overlapping pair and self-colliding
// object. It keeps nothing between frames, so there is nothing to update.
#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "collect.hpp"
#include "peer.hpp"
#include "reference.hpp"

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;
using ObjectBox = abcd::test::TriangleBox;  // the same box, tagged with an object index instead

class ExactPeer final : public Peer {
public:
    std::string name() const override { return "CGAL exact predicates (reference)"; }

    FrameResult frame(std::span<const Object> objects) override
    {
        const auto start = Clock::now();
        FrameResult out;

        std::vector<ObjectBox> boxes;
        for (std::uint32_t i = 0; i < objects.size(); ++i) {
            double lo[3], hi[3];
            std::fill(lo, lo + 3, std::numeric_limits<double>::max());
            std::fill(hi, hi + 3, -std::numeric_limits<double>::max());
            for (const glm::dvec3& p : abcd::test::world_positions(objects[i].mesh, objects[i].pose))
                for (int k = 0; k < 3; ++k) {
                    lo[k] = std::min(lo[k], p[k]);
                    hi[k] = std::max(hi[k], p[k]);
                }
            boxes.emplace_back(lo, hi, i);
        }
        std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
        CGAL::box_self_intersection_d(
            boxes.begin(), boxes.end(),
            [&](const ObjectBox& x, const ObjectBox& y) {
                candidates.emplace_back(std::min(x.info(), y.info()), std::max(x.info(), y.info()));
            },
            std::ptrdiff_t(10), CGAL::Box_intersection_d::CLOSED);  // touching counts
        for (std::uint32_t i = 0; i < objects.size(); ++i)
            if (objects[i].self_collision) candidates.emplace_back(i, i);
        std::sort(candidates.begin(), candidates.end());
        out.broad_ms = ms_since(start);

        const auto narrow_start = Clock::now();
        for (const auto& [a, b] : candidates) {
            const Object& x = objects[a];
            const Object& y = objects[b];
            auto pairs = a == b ? abcd::test::exact_self_pairs(x.mesh, x.pose)
                                : abcd::test::exact_pairs(x.mesh, x.pose, y.mesh, y.pose);
            if (!pairs.empty()) out.collisions.push_back({a, b, std::move(pairs)});
        }
        out.narrow_ms = ms_since(narrow_start);
        out.ms = ms_since(start);
        return out;
    }
};

}  // namespace

std::unique_ptr<Peer> make_exact() { return std::make_unique<ExactPeer>(); }

}  // namespace bench
