// The exact reference for intersection volumes: CGAL's corefinement of two
// closed meshes (Polygon_mesh_processing::corefine_and_compute_intersection)
// in exact arithmetic, then the volume of what it bounds
// (Polygon_mesh_processing::volume), rounded to a double once at the end.
#pragma once

#include "abcd/mesh.hpp"
#include "abcd/pose.hpp"

namespace bench {

/// The volume of the intersection of closed mesh `a` posed by `pose_a`
/// with closed mesh `b` posed by `pose_b`. Throws std::runtime_error where
/// CGAL cannot: a mesh that is not closed, or that intersects itself.
double exact_intersection_volume(abcd::MeshView a, const abcd::Pose& pose_a, abcd::MeshView b,
                                 const abcd::Pose& pose_b);

}  // namespace bench
