#include "partition.hpp"

#include <algorithm>
#include <numeric>

namespace abcd::detail {

std::vector<Sheet> partition(std::span<const glm::ivec2> sizes, int side)
{
    std::vector<std::size_t> order(sizes.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t l, std::size_t r) { return sizes[l].y > sizes[r].y; });

    std::vector<Sheet> sheets;
    Sheet sheet;
    int shelf_y = 0, shelf_height = 0, x = 0;
    auto close = [&] {
        if (!sheet.cells.empty()) sheets.push_back(std::move(sheet));
        sheet = Sheet{};
        shelf_y = shelf_height = x = 0;
    };
    for (const std::size_t c : order) {
        const glm::ivec2 size = sizes[c];
        if (size.x > side || size.y > side) {
            sheets.push_back(Sheet{size.x, size.y, {c}, {glm::ivec2(0)}});
            continue;
        }
        if (x + size.x > side) {  // next shelf
            shelf_y += shelf_height;
            shelf_height = x = 0;
        }
        if (shelf_y + size.y > side) close();
        sheet.cells.push_back(c);
        sheet.corners.emplace_back(x, shelf_y);
        x += size.x;
        shelf_height = std::max(shelf_height, size.y);
        sheet.width = std::max(sheet.width, x);
        sheet.height = std::max(sheet.height, shelf_y + size.y);
    }
    close();
    return sheets;
}

} // namespace abcd::detail
