// The GLSL files of glsl/, embedded at build time (cmake/embed_shaders.cmake).
#pragma once

#include <string_view>
#include <vector>

namespace abcd::detail {

struct ShaderSource {
    std::string_view name;  ///< file name in glsl/, e.g. "surface.geom"
    std::string_view text;
};

const std::vector<ShaderSource>& shader_sources();

}  // namespace abcd::detail
