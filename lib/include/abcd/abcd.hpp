// abcd: the whole public API in one include (each header also stands alone):
// the core library's, and abcd::io's (mesh_file, scene, shapes) where installed.
#pragma once

#include "abcd/context.hpp"
#include "abcd/debug_draw.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "abcd/mesh.hpp"
#include "abcd/option_table.hpp"
#include "abcd/options.hpp"
#include "abcd/picture.hpp"
#include "abcd/pose.hpp"
#include "abcd/result.hpp"
#include "abcd/version.hpp"
#include "abcd/volume.hpp"
#include "abcd/world.hpp"

// A library-only installation has no io headers; one with io gets them here
// too, so that a program written against the whole API still compiles.
#if __has_include("abcd/mesh_file.hpp")
#include "abcd/mesh_file.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#endif
