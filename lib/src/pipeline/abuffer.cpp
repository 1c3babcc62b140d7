#include "pipeline/abuffer.hpp"

#include <string>

#include "abcd/error.hpp"
#include "pipeline/fragment_lists.hpp"
#include "pipeline/stencil_routing.hpp"

namespace abcd::detail {

std::unique_ptr<ABuffer> ABuffer::make(ABufferKind kind)
{
    switch (kind) {
    case ABufferKind::Stencil:
        return std::make_unique<StencilRouting>();
    case ABufferKind::Lists:
        return std::make_unique<FragmentLists>();
    }
    throw Error("unknown A-buffer kind " + std::to_string(static_cast<int>(kind)));
}

}  // namespace abcd::detail
