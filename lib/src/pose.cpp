#include "abcd/pose.hpp"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "abcd/error.hpp"

namespace abcd {

Pose translation(const glm::dvec3& offset) { return glm::translate(Pose(1.0), offset); }

Pose rotation(double degrees, const glm::dvec3& axis)
{
    const double length = glm::length(axis);
    if (!std::isfinite(degrees) || !std::isfinite(length) || length == 0.0)
        throw InputError("rotation: the angle must be finite and the axis finite and not zero");
    return glm::rotate(Pose(1.0), glm::radians(degrees), axis / length);
}

Pose pose_from_rows(std::span<const double, 16> rows)
{
    Pose pose;
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) {
            const double v = rows[static_cast<std::size_t>(4 * row + col)];
            if (!std::isfinite(v))
                throw InputError("pose_from_rows: entry (" + std::to_string(row) + ", " + std::to_string(col) +
                                 ") is not finite");
            pose[col][row] = v;  // glm is column-major
        }
    return pose;
}

}  // namespace abcd
