// The data the shaders share with each other and with the C++ side
// (lib/src/gpu_layout.hpp mirrors every struct and binding point here, with
// static_asserts on sizes and offsets): change both together.

// Shader storage binding points.
#define BINDING_TOTALS 0        // Totals per cell (surface passes)
#define BINDING_TRIANGLES 3     // Triangle (triangle_setup.cpp's, the passes' input)
#define BINDING_DRAWN 4         // stencil routing, pass >= 1: the culled corners
#define BINDING_INDICES 5       // self-collision: the object's triangles, 3 uints each
#define BINDING_CELLS 6         // Cell
#define BINDING_PAIRINGS 7      // Pairing per cell
#define BINDING_LIST_COUNTS 8   // fragment lists: fragments per pixel
#define BINDING_LIST_HEADS 9    // fragment lists: per pixel, its run's first slot
#define BINDING_LIST_ROWS 10    // fragment lists: each row's first slot; [height] is the total
#define BINDING_LIST_FRAGMENTS 11 // fragment lists: the fragments as recorded (uvec4), in arrival order
#define BINDING_PCS 12          // compute reduction: the PCS count, then uvec3 PCSs
#define BINDING_LIST_PIXELS 13  // fragment lists: each recorded fragment's pixel and rank there (uvec2); after
                                // list_sort.comp, per slot the range of its PCS sweep
#define BINDING_LIST_RUN_KEYS 14 // fragment lists: per slot of the runs in arrival order, its sort key (uvec2)
#define BINDING_LIST_RECORDED 15 // fragment lists: fragments recorded (may pass the capacity)
#define BINDING_LIST_RUN_PIXELS 16 // fragment lists: per slot of the runs in arrival order, its pixel
#define BINDING_LIST_RANKS 18   // fragment lists deeper than list_sort.comp's CHUNK: each slot's ranks (uvec4)
#define BINDING_LIST_RUN_SOURCES 19 // fragment lists: per slot of the runs in arrival order, its record
#define BINDING_LIST_SORTED 20  // fragment lists: the runs, each sorted (list_sort.comp): the A-buffer
#define BINDING_VOLUME_CELLS 21    // volume.comp: per cell its corner, size, depth and vertex bases
#define BINDING_VOLUME_VERTICES 22 // volume.comp: both objects' vertices in each cell's pixels
#define BINDING_VOLUME_INDICES 23  // volume.comp: both objects' triangles, 3 uints each
#define BINDING_VOLUME_PIXELS 24   // volume.comp: per pixel its depths inside both (vec4)
#define BINDING_VOLUME_SAMPLES 25  // volume.comp: the gradient's samples

// Bit 31 of a fragment's triangle ID tells the object (view.hpp's kObjectBit).
#define OBJECT_BIT 0x80000000u

// Where surface buffering sends a kept fragment (surface_raster.hpp's
// SurfaceTarget): stencil routing's sample, with a count in pass 0, or the
// fragment lists, recorded or scattered (list_write.glsl).
#define TARGET_ROUTE 0
#define TARGET_ROUTE_COUNT 1
#define TARGET_LIST_RECORD 2
#define TARGET_LIST_SCATTER 3

struct Triangle {
    vec4 edge[3];        // per edge: normal, largest component 1 (xy), the triangle's extent lo, hi along it (zw),
                         // cell pixels from the cell's centre
    ivec4 span;          // the pixels its box reaches: first x, y, last x, y
    vec4 plane;          // depth gradient per pixel (xy), depth at the cell's centre (z), error bound (w)
    vec2 corner[3];      // the drawn triangle, cell pixels
    vec2 range;          // the triangle's own depth range (cut to just past the cell's)
    uint id;
    uint cell;
};

struct Cell {
    int x, y;            // corner pixel in the A-buffer
    int width, height;
    float depth;         // ROI depth extent, pixels
    float pad;
};

struct Totals {
    uint max_depth_complexity;      // deepest pixel's fragments
    uint fragments;
};

struct Pairing {
    float eps;           // pixels
    int self_offset;     // -1: pairs across two objects; else the object's first triangle in indices[]
};

// A fragment, in both A-buffers: triangle ID (with the object bit), depth
// interval [lo, hi] as float bits, cell.
