#include "exact_volume.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

namespace bench {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// The posed mesh in exact coordinates: each posed double is exact in the
// kernel, so the only rounding is the pose's own, as for abcd's queries.
Mesh exact_mesh(abcd::MeshView m, const abcd::Pose& pose, const char* name)
{
    Mesh out;
    std::vector<Mesh::Vertex_index> vertices;
    vertices.reserve(m.positions.size());
    for (const glm::vec3& p : m.positions) {
        const glm::dvec4 w = pose * glm::dvec4(glm::dvec3(p), 1.0);
        vertices.push_back(out.add_vertex(Kernel::Point_3(w.x, w.y, w.z)));
    }
    for (const glm::uvec3& t : m.triangles)
        if (t.x != t.y && t.y != t.z && t.z != t.x &&
            out.add_face(vertices[t.x], vertices[t.y], vertices[t.z]) == Mesh::null_face())
            throw std::runtime_error(std::string("exact_intersection_volume: mesh ") + name + " is not manifold");
    if (!CGAL::is_closed(out))
        throw std::runtime_error(std::string("exact_intersection_volume: mesh ") + name + " is not closed");
    if (PMP::does_self_intersect(out))
        throw std::runtime_error(std::string("exact_intersection_volume: mesh ") + name + " intersects itself");
    return out;
}

}  // namespace

double exact_intersection_volume(abcd::MeshView a, const abcd::Pose& pose_a, abcd::MeshView b, const abcd::Pose& pose_b)
{
    Mesh ma = exact_mesh(a, pose_a, "a"), mb = exact_mesh(b, pose_b, "b"), both;
    if (!PMP::corefine_and_compute_intersection(ma, mb, both))
        throw std::runtime_error("exact_intersection_volume: CGAL's corefinement gave no intersection mesh");
    return CGAL::to_double(PMP::volume(both));
}

}  // namespace bench
