// The picture renderer behind abcd::draw, for callers that hold their own
// proof that the context is current (World::draw).
#pragma once

#include <span>

#include "abcd/picture.hpp"

namespace abcd::detail {

class ContextBinding;

/// abcd::draw on `context`, which the caller has checked is current on this thread.
Image draw_on_current(const ContextBinding& context, std::span<const PictureObject> objects,
                      std::span<const Segment> segments, const PictureOptions& options);

}  // namespace abcd::detail
