// abcd: exact triangle-triangle intersection test (the narrow phase).
// See docs/narrowphase.md for the algorithm and its precision.
#pragma once

#include <glm/vec3.hpp>

#include "abcd/result.hpp"

namespace abcd::detail {

using abcd::Segment;

/// Whether the closed triangles p and q intersect (touching counts), decided exactly.
/// Degenerate triangles (collinear or coincident corners) are treated as the segment or point they are.
/// If they intersect and `segment` is not null, it receives an intersection segment (a == b for a single point),
/// computed in doubles: for non-coplanar triangles the segment of the intersection; for coplanar ones the longest
/// chord between vertices of the overlap polygon.
///
/// The yes/no answer uses only the exact predicates orient3d / orient2d; the
/// segment's endpoints are chosen exactly (a == b exactly when the
/// intersection is a single point; an endpoint that is a vertex of p or q is
/// that vertex) and otherwise computed in doubles. Inputs must be finite.
/// No heap allocation.
bool triangles_intersect(const glm::dvec3 p[3], const glm::dvec3 q[3], Segment* segment = nullptr);

}  // namespace abcd::detail
