// Tearing a sheet along a line as time goes on: the mesh edges that the line
// crosses are cut one after another as the tear front passes them, the
// vertices on a cut are duplicated so that each side has its own, and the
// two sides are pulled apart near the line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "abcd/mesh.hpp"

namespace abcd::detail {

struct TearLine {
    glm::dvec2 from{0.0};     ///< where the tear starts, (x, z) in the object frame
    glm::dvec2 to{1.0, 0.0};  ///< where it ends
    double speed = 1.0;       ///< metres / second of the front along the line (positive)
    double start = 0.0;       ///< seconds: the front leaves `from` then
    double opening = 0.04;    ///< metres: the gap between the sides, reached one band behind the front
    double band = 0.15;       ///< metres: how far from the line the sides are pulled (more than opening)
};

class Tear {
public:
    /// Finds the edges the line can cut in `rest`, the sheet untorn (its
    /// triangles are split into the two sides of the line by their centroids
    /// in the xz plane; an edge between the sides is cut when the front has
    /// passed its midpoint).
    Tear(MeshView rest, const TearLine& line);

    /// How far the front has gone along the line at time t. It runs on one
    /// band past the line's end, cutting nothing more there, so that the gap
    /// is full all along a finished tear; then it stops.
    double front(double t) const;
    /// Edges cut at time t; the triangles change exactly when this does.
    std::size_t cut(double t) const;
    /// Edges the line can cut at all.

    /// The sheet at time t: the rest positions, moved aside near the line,
    /// then one new vertex for each extra side a vertex has on the cut (in
    /// order of the vertex), and the rest triangles re-indexed to them. The
    /// triangle count and order do not change.
    void torn(double t, Mesh& out);

private:
    struct Edge {
        std::uint32_t a, b;  // a < b
        double s;            // the midpoint's place along the line
    };
    struct Copy {
        std::uint32_t vertex;  // of the rest mesh
        int side;              // +1, -1, or 0 when its triangles lie on both sides
    };

    void rebuild(std::size_t cut);

    TearLine line_;
    glm::dvec2 along_{1.0, 0.0}, across_{0.0, 1.0};
    double length_ = 0.0;
    std::vector<glm::vec3> rest_positions_;
    std::vector<glm::uvec3> rest_triangles_;
    std::vector<int> triangle_side_;
    std::vector<std::uint32_t> first_, incident_;  // triangles around each vertex (CSR)
    std::vector<Edge> candidates_;                 // by s

    // The topology for `built_` cut edges: every vertex of the result.
    std::size_t built_ = SIZE_MAX;
    std::vector<Copy> copies_;
    std::vector<glm::uvec3> triangles_;
};

}  // namespace abcd::detail
