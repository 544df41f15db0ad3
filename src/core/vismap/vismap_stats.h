// Visible fractions of a vismap, from the exact texel weights of src/core/hemicube/hemicube.h. Each
// texel counts with its value (vismapTexelValue): 0 or 1 in a binary map, its visible fraction in
// a coverage map, whose fractions are thus the weighted sums of its coverage.
//
//   visible_fraction: solid-angle weighted, over the hemisphere (local frames, hemisphere
//     images) or the whole sphere (global frames);
//   cosine_weighted_visible_fraction: weighted by the clamped cosine about the frame's axis,
//     normalized so an unoccluded frame gives 1. The axis is the view (+z) for hemicube frames,
//     and the pole (+y, the up vector) for hemisphere images, whose camera looks around +y.
//
// A binary local map (up to R = 1024) is summed run by run of its open texels, from per-row
// prefix sums of the weights: the same value whether it is read from its file or built in memory.
#pragma once

#include <memory>
#include <string>

#include "core/vismap/vismap.h"

namespace pbrt {

struct VisibleFractions {
    double visible = 0;         // solid-angle weighted
    double cosineWeighted = 0;  // clamped-cosine weighted
};

VisibleFractions visibleFractions(const Vismap& map);
// The exact fractions a coverage map records in its header (exact_visibility writes them) where
// both are given; otherwise visibleFractions. For per-vertex values (ply, render): a coverage
// map's cosine-weighted fraction summed from its texels carries the cosine's variation within
// each texel, the header's does not.
VisibleFractions recordedOrSummedFractions(const Vismap& map);

// Texels strictly between 0 and 1 (coverage maps; 0 for binary ones).
int64_t fractionalTexels(const Vismap& map);

// What `pbrt-vismap stats` prints of a vismap file's bytes, checked as decodeVismap checks them
// (VismapError on damage, with the decoder's message): a binary local map's fractions are summed
// from its run-length streams without expanding the texels.
struct VismapSummary {
    VismapHeader header;
    VisibleFractions fractions;
    int64_t fractionalTexels = 0;
};
VismapSummary summarizeVismap(const std::string& bytes, const std::string& name);
// The same for bytes inspectVismap has already checked (info is its result): no second CRC.
VismapSummary summarizeVismap(const std::string& bytes, const VismapFileInfo& info,
                              const std::string& name);

// The weight tables of a resolution stay built while someone holds them: a tool reading
// thousands of maps of one resolution holds them for its life.
struct FractionTables;
std::shared_ptr<const FractionTables> sharedFractionTables(int resolution);

}  // namespace pbrt
