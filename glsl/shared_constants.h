// The numbers the shaders and the C++ side must agree on, each written once.
// The shaders include this file (through layout.glsl, or directly; gl.cpp
// resolves the #include), the library through gpu_layout.hpp, which gives
// each a type, and the tests through the library's headers. So it is
// written in what GLSL's preprocessor and C++'s share: #define, #ifndef,
// integer and float literals, // comments.
#ifndef ABCD_SHARED_CONSTANTS_H
#define ABCD_SHARED_CONSTANTS_H

// Shader storage binding points. An adopted context's points
// 0..BINDING_VOLUME_SAMPLES are saved and restored (lib/src/gl/gl_state.cpp),
// so a new point goes below that or moves the end.
#define BINDING_TOTALS 0        // Totals per cell (surface passes)
#define BINDING_DUMP 1          // the A-buffer dumps' output (tests/glsl/abuffer_dump.comp, stencil_dump.comp)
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
#define BINDING_LIST_RANKS 18   // fragment lists deeper than LIST_SORT_CHUNK: each slot's ranks (uvec4)
#define BINDING_LIST_RUN_SOURCES 19 // fragment lists: per slot of the runs in arrival order, its record
#define BINDING_LIST_SORTED 20  // fragment lists: the runs, each sorted (list_sort.comp): the A-buffer
#define BINDING_VOLUME_CELLS 21     // volume.comp: per cell its corner, size, depth and first triangle
#define BINDING_VOLUME_TRIANGLES 22 // volume.comp: each view's drawn triangles' corners in its pixels
#define BINDING_VOLUME_PIXELS 23    // volume.comp: per pixel its depths inside both (vec4)
#define BINDING_VOLUME_SAMPLES 24   // volume.comp: the gradient's samples

// The transform feedback buffer of the PCS reduction (pcs_reduce.geom).
#define FEEDBACK_BUFFER 0

// Texture units of stencil routing's textures, and the image unit that
// pass 0 counts into. An adopted context's units 0..TEXTURE_UNIT_COUNTS and
// image unit IMAGE_UNIT_COUNTS are saved and restored (lib/src/gl/gl_state.cpp).
#define TEXTURE_UNIT_FRAGMENTS 0 // the routed samples (usampler2DMSArray)
#define TEXTURE_UNIT_STENCIL 0   // the routing stencil (tests/glsl/stencil_dump.comp)
#define TEXTURE_UNIT_COUNTS 1    // fragments per pixel (usampler2D)
#define IMAGE_UNIT_COUNTS 0      // the same, counted (surface.frag, pass 0)

// Bit 31 of a fragment's triangle ID tells the object.
#define OBJECT_BIT 0x80000000u

// Where surface buffering sends a kept fragment (surface.frag's TARGET):
// stencil routing's sample, with a count in pass 0, or the fragment lists,
// recorded or scattered (list_write.glsl).
#define TARGET_ROUTE 0
#define TARGET_ROUTE_COUNT 1
#define TARGET_LIST_RECORD 2
#define TARGET_LIST_SCATTER 3

// Pixels by which conservative mode grows a pixel square: above the
// rounding of an edge test at any pixel of a cell up to 10,922 px wide
// (1.95e-3 px, docs/conservative.md "Rounding"). Fast mode's: a centre on
// a shared edge goes to both triangles, never to neither.
#define CONSERVATIVE_SLACK (1.0 / 256.0)
#define FAST_SLACK (1.0 / 4096.0)

// llvmpipe ends a shader's loops silently after 65535 iterations in all,
// so the long loops run a chunk an invocation, the dispatch's y or z
// choosing which. cell_totals.comp: pixels a workgroup (8 lanes, 512
// pixels each); list_sort.comp and pcs_reduce.comp: the other fragments of
// a pixel that one fragment meets.
#define CELL_TOTALS_CHUNK (8u * 512u)
#define LIST_SORT_CHUNK 4096u
#define PCS_REDUCE_CHUNK 4096u
// list_sort.comp: runs of LIST_SORT_LONG slots or more are filed
// LIST_SORT_SLOTS slots an invocation.
#define LIST_SORT_SLOTS 8u
#define LIST_SORT_LONG 64u

#endif
