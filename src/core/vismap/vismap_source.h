// Where the tools read vismaps from, in either layout: a vismap file; a bundle (a directory of
// chunk files, core/vismap/bundle.h), one chunk file, or one frame of a bundle ("BUNDLE:N");
// and a sequence's frames by index, from a bundle or from the seed's per-frame files
// base.<frame>.ext. pbrt-vismap, pbrt-prt and --resume read through this, so that every reader
// takes both layouts.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/vismap/bundle.h"
#include "core/vismap/vismap.h"

namespace pbrt {

// One map to read: a file, or a frame of a bundle.
struct VismapRef {
    std::string name;  // for messages and output: the file, or "bunny.vismaps[17]"
    std::string file;  // the file (empty for a bundle's frame)
    int64_t frame = -1;
    std::shared_ptr<const BundleReader> bundle;

    std::string bytes() const;  // the vismap file's bytes
    Vismap read() const;        // decoded (VismapError naming `name`)
};

// Whether the path is a bundle: a directory that holds chunk files or is named *.vismaps, or a
// chunk file itself.
bool isBundle(const std::string& path);

// The maps a path names: a bundle's (or chunk's) frames in ascending order, the frame N of
// "BUNDLE:N", or the one vismap file. Throws VismapError for a missing path, a bundle without
// the frame asked for, or a chunk that is not whole.
std::vector<VismapRef> vismapRefs(const std::string& path);

// A sequence's frames by index: base names a bundle, or the per-frame files base.<frame>.ext.
class VismapSequence {
  public:
    explicit VismapSequence(const std::string& base);
    bool bundled() const { return bundle_ != nullptr; }
    // The frame, or nullopt where the sequence has none (a skipped vertex).
    std::optional<VismapRef> frame(int64_t index) const;
    const std::string& base() const { return base_; }

  private:
    std::string base_;
    std::shared_ptr<const BundleReader> bundle_;
};

}  // namespace pbrt
