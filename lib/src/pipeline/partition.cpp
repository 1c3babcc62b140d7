#include "pipeline/partition.hpp"

#include <algorithm>
#include <numeric>

namespace abcd::detail {

std::vector<ABufferLayout> partition(std::span<const glm::ivec2> sizes, int side)
{
    std::vector<std::size_t> order(sizes.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return sizes[l].y > sizes[r].y; });

    std::vector<ABufferLayout> layouts;
    ABufferLayout layout;
    int shelf_y = 0, shelf_height = 0, x = 0;
    auto close = [&] {
        if (!layout.cells.empty()) layouts.push_back(std::move(layout));
        layout = ABufferLayout{};
        shelf_y = shelf_height = x = 0;
    };
    for (const std::size_t c : order) {
        const glm::ivec2 size = sizes[c];
        if (size.x > side || size.y > side) {
            layouts.push_back(ABufferLayout{size.x, size.y, {c}, {glm::ivec2(0)}});
            continue;
        }
        if (x + size.x > side) {  // next shelf
            shelf_y += shelf_height;
            shelf_height = x = 0;
        }
        if (shelf_y + size.y > side) close();
        layout.cells.push_back(c);
        layout.corners.emplace_back(x, shelf_y);
        x += size.x;
        shelf_height = std::max(shelf_height, size.y);
        layout.width = std::max(layout.width, x);
        layout.height = std::max(layout.height, shelf_y + size.y);
    }
    close();
    return layouts;
}

}  // namespace abcd::detail
