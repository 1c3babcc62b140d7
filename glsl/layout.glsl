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
#define BINDING_LIST_HEADS 9    // fragment lists: per pixel, its run's first slot
#define BINDING_LIST_ROWS 10    // fragment lists: each row's first slot; [height] is the total
#define BINDING_LIST_FRAGMENTS 11 // fragment lists: the fragments as recorded (uvec4), in arrival order
#define BINDING_PCS 12          // compute reduction: the PCS count, then uvec3 PCSs
#define BINDING_LIST_PIXELS 13  // fragment lists: each recorded fragment's pixel and rank there (uvec2); after
                                // list_sort.comp, per slot the range of its PCS sweep
#define BINDING_LIST_RUN_KEYS 14 // fragment lists: per slot of the runs in arrival order, its sort key (uvec2)
#define BINDING_LIST_RECORDED 15 // fragment lists: fragments recorded (may pass the capacity)
#define BINDING_LIST_RUN_PIXELS 16 // fragment lists: per slot of the runs in arrival order, its pixel
#define BINDING_DRAW_LIST 17    // fragment lists: the indirect draw of the triangles not rasterised in the
                                // setup, then their indices
#define BINDING_LIST_RANKS 18   // fragment lists deeper than list_sort.comp's CHUNK: each slot's ranks (uvec4)
#define BINDING_LIST_RUN_SOURCES 19 // fragment lists: per slot of the runs in arrival order, its record
#define BINDING_LIST_SORTED 20  // fragment lists: the runs, each sorted (list_sort.comp): the A-buffer

// Most pixels of a triangle's box that surface_setup.comp rasterises itself
// for the fragment lists; a larger triangle is drawn (gpu_layout.hpp's
// kRasterPixels). Measured on llvmpipe: 1024 beats 64 and 256 on the bundled
// scenes, and it keeps an invocation's loop far within llvmpipe's 65,535
// iterations.
#define RASTER_PIXELS 1024u

// Bit 31 of a fragment's triangle ID tells the object (view.hpp's kObjectBit).
#define OBJECT_BIT 0x80000000u

// Where surface buffering sends a kept fragment (surface_raster.hpp's
// SurfaceTarget): stencil routing's sample, with a count in pass 0, or the
// fragment lists, recorded or scattered (list_write.glsl).
#define TARGET_ROUTE 0
#define TARGET_ROUTE_COUNT 1
#define TARGET_LIST_RECORD 2
#define TARGET_LIST_SCATTER 3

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
