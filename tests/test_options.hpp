// The options every end-to-end, stability, scene and world test starts from:
// the library's defaults, except for the A-buffer and the reduction, which
// ABCD_TEST_PIPELINE=ABUFFER+REDUCTION (stencil or lists, feedback or
// compute) can choose. ctest runs those tests with the defaults and again,
// as "stencil: ...", with stencil+feedback, the paper's own pipeline, so that
// both A-buffers and both reductions answer every case.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "abcd/options.hpp"

namespace abcd::test {

inline Options options()
{
    static const Options chosen = [] {
        Options o;
        const char* pipeline = std::getenv("ABCD_TEST_PIPELINE");
        if (!pipeline || !*pipeline) return o;
        const std::string v = pipeline;
        const auto plus = v.find('+');
        const std::string abuffer = v.substr(0, plus), reduction = plus == v.npos ? "" : v.substr(plus + 1);
        if ((abuffer != "stencil" && abuffer != "lists") || (reduction != "feedback" && reduction != "compute"))
            throw std::invalid_argument("ABCD_TEST_PIPELINE=" + v + ": expected stencil|lists + feedback|compute");
        o.abuffer = abuffer == "stencil" ? ABufferKind::Stencil : ABufferKind::Lists;
        o.reduction = reduction == "feedback" ? Reduction::TransformFeedback : Reduction::Compute;
        return o;
    }();
    return chosen;
}

}  // namespace abcd::test
