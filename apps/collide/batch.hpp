// collide --batch: many queries in one process, one context (docs/batch.md).
#pragma once
#include <string>

#include "abcd/options.hpp"
#include "abcd/picture.hpp"
#include "abcd/volume.hpp"

namespace collide {

/// Which lines of a batch run the intersection volume too, and with what.
struct BatchVolume {
    bool every_line = false;       ///< --volume: lines without a "volume" key run it
    abcd::VolumeOptions defaults;  ///< the --volume-* options, which a line's "volume" object overrides
};

/// Runs the queries of `path` ("-": standard input), a JSON object a line,
/// in one context and Detector, and prints one JSON line a query on stdout,
/// flushed. `defaults` are the command line's options, which a line's
/// "options" override field by field; `volume` says the same of the
/// intersection volume and a line's "volume". A bad line prints an error line (and
/// its reason on stderr) and the rest still run. Returns collide's exit
/// status: 1 if the machine failed a query (or has no context), else 2 if
/// any line was bad input (or the file cannot be read), else 0. A
/// `picture_dir` gets a picture a query (write_query_picture), from `view`,
/// and each line says its file as "picture".
int run_batch(const std::string& path, const abcd::Options& defaults, const BatchVolume& volume,
              const std::string& picture_dir, const abcd::PictureOptions& view);

}  // namespace collide
