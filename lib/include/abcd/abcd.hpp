// abcd: the whole public API in one include (each header also stands alone).
#pragma once

#include "abcd/context.hpp"
#include "abcd/debug_draw.hpp"
#include "abcd/detector.hpp"
#include "abcd/error.hpp"
#include "abcd/log.hpp"
#include "abcd/mesh.hpp"
#include "abcd/options.hpp"
#include "abcd/picture.hpp"
#include "abcd/pose.hpp"
#include "abcd/result.hpp"
#include "abcd/scene.hpp"
#include "abcd/shapes.hpp"
#include "abcd/version.hpp"
#include "abcd/volume.hpp"
#include "abcd/world.hpp"
