#include "collect.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/mat3x3.hpp>

namespace bench {

RigidPose split_pose(const abcd::Pose& pose, std::size_t object)
{
    const auto refuse = [&](const char* why) {
        return std::invalid_argument("object " + std::to_string(object) + ": " + why +
                                     " (FCL and Bullet take a rotation, a translation and a uniform scale)");
    };
    // glm is column-major: pose[c][3] is the bottom row.
    if (pose[0][3] != 0.0 || pose[1][3] != 0.0 || pose[2][3] != 0.0 || pose[3][3] != 1.0)
        throw refuse("the pose is projective");
    const glm::dmat3 linear(pose);
    const double scale = std::cbrt(glm::determinant(linear));
    if (!std::isfinite(scale) || scale <= 0.0) throw refuse("the pose is singular or mirrors");
    RigidPose out{linear / scale, glm::dvec3(pose[3]), scale};
    // Orthonormal up to rounding: glm::rotate and products of a few of them
    // stay within 1e-15; a real shear or non-uniform scale is far above 1e-9.
    const glm::dmat3 gram = glm::transpose(out.rotation) * out.rotation;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            if (std::abs(gram[c][r] - (c == r ? 1.0 : 0.0)) > 1e-9) throw refuse("the pose shears or scales unevenly");
    return out;
}

std::vector<RigidPose> split_poses(const char* peer, std::span<const Object> objects, std::size_t previous)
{
    if (previous != 0 && objects.size() != previous)
        throw std::invalid_argument(std::string(peer) + " peer: " + std::to_string(objects.size()) + " objects, " +
                                    std::to_string(previous) + " in the previous frame");
    std::vector<RigidPose> poses;
    for (std::size_t i = 0; i < objects.size(); ++i) poses.push_back(split_pose(objects[i].pose, i));
    return poses;
}

void PairCollector::add(std::uint32_t a, std::uint32_t ta, std::uint32_t b, std::uint32_t tb)
{
    if (a > b || (a == b && ta > tb)) {
        std::swap(a, b);
        std::swap(ta, tb);
    }
    pairs_[{a, b}].push_back({ta, tb});
}

std::vector<ObjectPairs> PairCollector::finish(std::span<const Object> objects) const
{
    std::vector<ObjectPairs> out;
    for (const auto& [key, reported] : pairs_) {
        ObjectPairs entry{key.first, key.second, reported};
        if (key.first == key.second) {
            const auto& triangles = objects[key.first].mesh.triangles;
            std::erase_if(entry.pairs, [&](const abcd::TrianglePair& p) {
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j)
                        if (triangles[p.a][i] == triangles[p.b][j]) return true;  // adjacent, or the triangle itself
                return false;
            });
        }
        std::sort(entry.pairs.begin(), entry.pairs.end());
        entry.pairs.erase(std::unique(entry.pairs.begin(), entry.pairs.end()), entry.pairs.end());
        if (!entry.pairs.empty()) out.push_back(std::move(entry));
    }
    return out;  // std::map iterates in (a, b) order
}

}  // namespace bench
