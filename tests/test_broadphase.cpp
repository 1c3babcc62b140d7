// The broad phase over many objects against brute force.
#include <catch2/catch.hpp>

#include <random>

#include <glm/common.hpp>

#include "pipeline/broadphase.hpp"

using namespace abcd::detail;

TEST_CASE("sort and sweep finds exactly the overlapping box pairs of brute force", "[broadphase]")
{
    std::mt19937_64 rng(5);
    for (const std::size_t n : {0u, 1u, 2u, 10u, 100u, 1000u}) {
        for (int layout = 0; layout < 3; ++layout) {
            std::uniform_real_distribution<double> where(0.0, 100.0), size(0.0, 8.0);
            std::vector<Aabb> boxes(n);
            for (std::size_t i = 0; i < n; ++i) {
                glm::dvec3 lo{where(rng), where(rng), where(rng)};
                if (layout == 1) lo.y = lo.z = 0.0;                  // all along one line
                if (layout == 2) lo = glm::round(lo / 10.0) * 10.0;  // touching and coincident boxes
                const glm::dvec3 extent = layout == 2 ? glm::dvec3(10.0) : glm::dvec3(size(rng), size(rng), size(rng));
                boxes[i] = {lo, lo + extent};
            }
            if (n > 3) boxes[3] = Aabb{};  // an empty box pairs with nothing
            std::vector<std::pair<std::uint32_t, std::uint32_t>> brute;
            for (std::uint32_t i = 0; i < n; ++i)
                for (std::uint32_t j = i + 1; j < n; ++j)
                    if (!boxes[i].empty() && !boxes[j].empty() && overlap(boxes[i], boxes[j])) brute.emplace_back(i, j);
            INFO(n << " boxes, layout " << layout << ": " << brute.size() << " overlapping pairs");
            CHECK(overlapping_pairs(boxes) == brute);
            if (n == 1000) CHECK(brute.size() > 100);
        }
    }
}
