// Telling a picture's colours apart: shading scales a palette colour by a
// factor from kAmbient to 1 (abcd/picture.hpp), so a surface keeps its hue
// and saturation, and pixels of one colour can be counted.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "abcd/picture.hpp"

namespace abcd::test {

/// Pixels of `colour` as shading leaves it among `pixels`, `channels` bytes
/// a pixel (RGB or RGBA); edge pixels, blended by multisampling, mostly
/// fall out.
inline std::size_t shaded_pixels(std::span<const std::uint8_t> pixels, int channels, const glm::vec3& colour)
{
    const float top = std::max({colour.r, colour.g, colour.b}) * 255.0f;
    std::size_t count = 0;
    for (std::size_t i = 0; i + 2 < pixels.size(); i += static_cast<std::size_t>(channels)) {
        const float r = pixels[i], g = pixels[i + 1], b = pixels[i + 2];
        const float k = std::max({r, g, b}) / top;
        if (k < palette::kAmbient - 0.03f || k > 1.02f) continue;
        if (std::abs(r - colour.r * 255.0f * k) <= 5.0f && std::abs(g - colour.g * 255.0f * k) <= 5.0f &&
            std::abs(b - colour.b * 255.0f * k) <= 5.0f)
            ++count;
    }
    return count;
}

}  // namespace abcd::test
