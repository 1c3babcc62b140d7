// collide's picture and export colours: apart from picture.hpp, for the
// tests that look for them in the files collide writes.
#pragma once
#include <glm/vec3.hpp>

namespace collide {

/// The colours, as RGB in [0, 1]. Shading scales a colour by a factor
/// in [kAmbient, 1], so a surface keeps the hue and saturation given here:
/// that is how the tests tell a highlight from the rest.
namespace palette {
inline constexpr glm::vec3 kBackground{1.0f, 1.0f, 1.0f};
inline constexpr glm::vec3 kBaseA{0.55f, 0.62f, 0.74f};       // grey-blue
inline constexpr glm::vec3 kBaseB{0.78f, 0.72f, 0.60f};       // grey-beige
inline constexpr glm::vec3 kHighlightA{0.90f, 0.12f, 0.10f};  // red
inline constexpr glm::vec3 kHighlightB{0.10f, 0.70f, 0.20f};  // green
inline constexpr glm::vec3 kSegment{0.05f, 0.05f, 0.05f};     // near black, over both highlights
inline constexpr float kAmbient = 0.35f;
}  // namespace palette

}  // namespace collide
