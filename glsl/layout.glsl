// The data the shaders share with each other and with the C++ side
// (lib/src/gl/gpu_layout.hpp mirrors every struct here, with static_asserts on
// sizes and offsets): change both together. The numbers both sides use are
// in shared_constants.h.
#include "shared_constants.h"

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
