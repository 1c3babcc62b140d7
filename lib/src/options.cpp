// The ranges of Options, checked before a query does any work.
#include "abcd/options.hpp"

#include <cmath>
#include <string>

#include "abcd/error.hpp"
#include "message.hpp"

namespace abcd {

using detail::number;

void Options::validate() const
{
    if (resolution < 0 || resolution > 4096)
        throw InputError("option resolution=" + std::to_string(resolution) + " is outside 0..4096");
    if (resolution == 0 && !(std::isfinite(edge_pixels) && edge_pixels > 0.0))
        throw InputError("option edge_pixels=" + number(edge_pixels) + " must be positive");
    if (resolution == 0 && pixel_budget < 256)
        throw InputError("option pixel_budget=" + std::to_string(pixel_budget) + " must be at least 256 (16 x 16)");
    if (eps && !(std::isfinite(*eps) && *eps >= 0.0))
        throw InputError("option eps=" + number(*eps) + " must be finite and not negative");
    if (max_passes < 1 || max_passes > kMaxPasses)
        throw InputError("option max_passes=" + std::to_string(max_passes) + " is outside 1.." +
                         std::to_string(kMaxPasses) + " (the 8-bit stencil routes at most 254 fragments a pixel)");
    if (max_queries < 1 || max_queries > 10000000)
        throw InputError("option max_queries=" + std::to_string(max_queries) + " is outside 1..10000000");
    if (max_memory_mib < 1)
        throw InputError("option max_memory_mib=" + std::to_string(max_memory_mib) + " must be at least 1");
    if (axis != Axis::Auto && axis != Axis::X && axis != Axis::Y && axis != Axis::Z && axis != Axis::Skew)
        throw InputError("option axis has an unknown value");
    if (mode != Mode::Fast && mode != Mode::Conservative) throw InputError("option mode has an unknown value");
    if (abuffer != ABufferKind::Stencil && abuffer != ABufferKind::Lists)
        throw InputError("option abuffer has an unknown value");
    if (reduction != Reduction::TransformFeedback && reduction != Reduction::Compute)
        throw InputError("option reduction has an unknown value");
    if (views != 1 && views != 3) throw InputError("option views=" + std::to_string(views) + " must be 1 or 3");
    if (pixel_size && !(std::isfinite(*pixel_size) && *pixel_size > 0.0))
        throw InputError("option pixel_size=" + number(*pixel_size) + " must be finite and positive");
    if (abuffer_side < 16 || abuffer_side > 4096)
        throw InputError("option abuffer_side=" + std::to_string(abuffer_side) + " is outside 16..4096");
}

}  // namespace abcd
