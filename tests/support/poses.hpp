// Real meshes in tests: loading them once, and placing them against each other.
#pragma once

#include <limits>
#include <map>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "abcd/detector.hpp"
#include "abcd/mesh_file.hpp"

namespace abcd::test {

/// Loads each mesh file once per test run.
inline const Mesh& mesh(const std::string& path)
{
    static std::map<std::string, Mesh> cache;
    auto it = cache.find(path);
    if (it == cache.end()) it = cache.emplace(path, load_mesh(path)).first;
    return it->second;
}

inline std::string data(const char* name) { return std::string(ABCD_DATA_DIR) + "/" + name; }
inline std::string model(const char* name) { return std::string(ABCD_TESTMODELS_DIR) + "/" + name; }

struct Box {
    glm::dvec3 lo, hi;
    glm::dvec3 centre() const { return (lo + hi) * 0.5; }
    double diagonal() const { return glm::length(hi - lo); }
};

inline Box box(const Mesh& m)
{
    Box b{glm::dvec3(std::numeric_limits<double>::max()), glm::dvec3(-std::numeric_limits<double>::max())};
    for (const auto& p : m.positions) {
        b.lo = glm::min(b.lo, glm::dvec3(p));
        b.hi = glm::max(b.hi, glm::dvec3(p));
    }
    return b;
}

// A pose that scales `m` to a bounding-box diagonal of `size`, turns it by
// `degrees` about `axis` and puts its box centre at `centre`.
inline Pose fit(const Mesh& m, double size, glm::dvec3 centre, double degrees = 0.0, glm::dvec3 axis = {0, 1, 0})
{
    const Box b = box(m);
    Pose pose = glm::translate(Pose(1.0), centre);
    pose = glm::rotate(pose, glm::radians(degrees), glm::normalize(axis));
    pose = glm::scale(pose, glm::dvec3(size / b.diagonal()));
    return glm::translate(pose, -b.centre());
}

/// The deep interpenetration of the accuracy figures: the bunny and the
/// Wuson at the same size (box diagonal 2), nearly concentric, the Wuson
/// turned 90 degrees, so that the ROI is about the whole objects.
struct MeshPair {
    const Mesh& a;
    const Mesh& b;
    Pose pose_a, pose_b;
};

inline MeshPair deep_interpenetration()
{
    const Mesh& bunny = mesh(data("bunny.obj"));
    const Mesh& wuson = mesh(model("OFF/Wuson.off"));
    return {bunny, wuson, fit(bunny, 2.0, {0, 0, 0}), fit(wuson, 2.0, {0.05, 0.0, 0.0}, 90.0)};
}

}  // namespace abcd::test
