// The data the shaders share with each other and with the C++ side
// (lib/src/gpu_layout.hpp mirrors every struct and binding point here, with
// static_asserts on sizes and offsets): change both together.

// Shader storage binding points.
#define BINDING_TOTALS 0        // Totals per cell (surface passes)
#define BINDING_VERTICES 2      // Vertex, three a triangle (setup input)
#define BINDING_TRIANGLES 3     // Triangle (setup output, pass input)
#define BINDING_DRAWN 4         // stencil routing, pass >= 1: the culled corners
#define BINDING_INDICES 5       // self-collision: the object's triangles, 3 uints each
#define BINDING_CELLS 6         // Cell
#define BINDING_PAIRINGS 7      // Pairing per cell
#define BINDING_LIST_COUNTS 8   // fragment lists: fragments per pixel
#define BINDING_LIST_HEADS 9    // fragment lists: per pixel, its run's start within the row
#define BINDING_LIST_ROWS 10    // fragment lists: each row's first slot; [height] is the total
#define BINDING_LIST_FRAGMENTS 11 // fragment lists: the fragments as recorded, uvec4 each
#define BINDING_PCS 12          // compute reduction: the PCS count, then uvec3 PCSs
#define BINDING_LIST_PIXELS 13  // fragment lists: each recorded fragment's pixel and rank there (uvec2)
#define BINDING_LIST_INDEX 14   // fragment lists: per slot of a pixel's run, the recorded fragment there
#define BINDING_LIST_RECORDED 15 // fragment lists: fragments recorded (may pass the capacity)

struct Vertex {
    float x, y, depth;   // pixels from the cell's corner; depth in pixels from the ROI's near side
    uint id;             // triangle ID with the object bit
    uint cell;           // index into cells[]
};

struct Triangle {
    vec2 corner[3];      // the enlarged triangle, cell pixels (all zero: culled)
    vec2 p[3];           // the original, counter-clockwise
    vec4 plane;          // depth gradient per pixel (xy), depth at p[0] (z), 1 if edge-on (w)
    vec2 range;          // the triangle's own depth range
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
