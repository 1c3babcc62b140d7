// abcd: procedural meshes (ground grid, cloth patch, sphere, capsule, spike)
// for scenes and tests.
#pragma once
#include "abcd/export.hpp"

#include "abcd/mesh.hpp"

namespace abcd {

// Every shape is y-up in its own frame, with welded vertices (neighbouring
// triangles share indices, which self-collision relies on) and triangles
// counter-clockwise seen from outside: from +y for the open, flat ones.
// Every function throws abcd::Error naming the first option out of range.

/// A flat rectangle in the xz plane, centred on the origin, facing +y.
struct GroundOptions {
    double size_x = 4.0;  ///< extent along x, metres
    double size_z = 4.0;  ///< extent along z, metres
    int cells_x =
        31;  ///< quads along x (two triangles each): 31 x 31 gives 1922 triangles, the paper's ground of about 1.9K
    int cells_z = 31;  ///< quads along z
};
/// 2 cells_x cells_z triangles, open. Cells from 1 to 4096 a side.
ABCD_API Mesh ground_grid(const GroundOptions& options = {});

/// A cloth patch: the same flat rectangle, counted by vertices as cloth is.
struct ClothOptions {
    double size_x = 1.0;  ///< extent along x, metres
    double size_z = 1.0;  ///< extent along z, metres
    int vertices_x = 22;  ///< vertices along x: 22 x 22 is the paper's self-colliding cloth (882 triangles)
    int vertices_z = 22;  ///< vertices along z
};
/// 2 (vertices_x - 1)(vertices_z - 1) triangles, open. From 2 to 4097 vertices a side.
ABCD_API Mesh cloth_patch(const ClothOptions& options = {});

/// A UV sphere centred on the origin, poles on the y axis.
struct SphereOptions {
    double radius = 0.5;  ///< metres (positive, as every size here)
    int rings = 16;       ///< latitude bands, pole to pole (at least 2)
    int segments = 24;    ///< longitude segments (at least 3); 16 x 24 gives 720 triangles
};
/// 2 segments (rings - 1) triangles, closed.
ABCD_API Mesh uv_sphere(const SphereOptions& options = {});

/// A capsule along the y axis, centred on the origin: a cylinder with a
/// hemisphere at each end.
struct CapsuleOptions {
    double radius = 0.1;  ///< metres
    double length = 0.6;  ///< of the cylinder between the hemispheres' centres, metres (positive)
    int segments = 12;    ///< around the axis (at least 3)
    int cap_rings = 4;    ///< latitude bands per hemisphere (at least 1)
    int body_rings = 8;   ///< bands along the cylinder (at least 1): deformations bend it there
};
/// 2 segments (2 cap_rings + body_rings - 1) triangles, closed: 360 at the
/// defaults, the paper's capsule.
ABCD_API Mesh capsule(const CapsuleOptions& options = {});

/// A thin cone standing on the origin, its tip at (0, height, 0): the sharp
/// objects that tear the paper's cloth.
struct SpikeOptions {
    double radius = 0.02;  ///< of the base, metres
    double height = 0.4;   ///< metres
    int segments = 35;     ///< around the axis (at least 3)
    int rings = 30;        ///< bands from the base to the tip (at least 1); 35 x 30 gives 2100 triangles
};
/// 2 segments rings triangles, closed (a flat base, a point at the tip).
ABCD_API Mesh spike(const SpikeOptions& options = {});

}  // namespace abcd
