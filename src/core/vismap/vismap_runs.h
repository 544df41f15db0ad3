// The runs of open texels of a binary local map's face, straight from its run-length stream
// (core/vismap/rle.h), row by row: what sums over the open texels need, without expanding them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "core/hemicube/hemicube.h"
#include "core/vismap/rle.h"

namespace pbrt {

// Calls piece(j, i0, i1) for every run of open texels of the face's stream within row j
// (texels i0 <= i < i1), in stream order; a run that crosses rows gives one piece a row. False
// where the stream is not valid (the checks of rleDecode) or opens a texel below the horizon of
// the local face f: the caller then decodes the map (decodeVismap) for its message.
template <class Piece>
bool forEachOpenRowPiece(const uint8_t* data, size_t size, int resolution, int f, Piece&& piece) {
    const size_t R = static_cast<size_t>(resolution), count = R * R;
    const TexelRange above = localTexelRange(static_cast<CubeFace>(f), resolution);
    size_t pos = 0, filled = 0, i = 0, j = 0;  // (i, j): the texel at `filled`
    bool one = true, first = true;
    while (filled < count) {
        if (pos >= size) return false;
        uint32_t run = data[pos];
        if (run < 0x80) {
            ++pos;
        } else {
            try {
                run = rleReadVarint(data, size, pos);
            } catch (const RleError&) {
                return false;
            }
        }
        if ((run == 0 && !first) || run > count - filled) return false;
        first = false;
        filled += run;
        if (!one) {
            i += run;
            if (i >= R) {
                j += i / R;
                i %= R;
            }
        } else {
            for (size_t left = run; left > 0;) {
                const size_t n = std::min(left, R - i);
                if (j < size_t(above.j0) || j >= size_t(above.j1) || i < size_t(above.i0) ||
                    i + n > size_t(above.i1))
                    return false;
                piece(j, i, i + n);
                left -= n;
                i += n;
                if (i == R) {
                    i = 0;
                    ++j;
                }
            }
        }
        one = !one;
    }
    return pos == size;
}

// The same pieces from a decoded face (one byte a texel, nonzero open), within the above-horizon
// rectangle: for a map read from a valid file, exactly the pieces of its stream, in its order.
template <class Piece>
void forEachOpenRowPiece(const uint8_t* bits, int resolution, int f, Piece&& piece) {
    const size_t R = static_cast<size_t>(resolution);
    const TexelRange above = localTexelRange(static_cast<CubeFace>(f), resolution);
    for (size_t j = size_t(above.j0); j < size_t(above.j1); ++j) {
        const uint8_t* row = bits + j * R;
        for (size_t i = size_t(above.i0); i < size_t(above.i1);) {
            if (!row[i]) {
                ++i;
                continue;
            }
            size_t e = i + 1;
            while (e < size_t(above.i1) && row[e]) ++e;
            piece(j, i, e);
            i = e;
        }
    }
}

}  // namespace pbrt
