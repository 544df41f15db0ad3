// Labels and colour bars drawn into the tools' pictures (pbrt-vismap decode's unfolded cube,
// pbrt-vismap render's mesh): a 3x5-pixel font of the few characters they need, scaled by
// whole pixels and outlined so that it reads on any background.
#pragma once

#include <algorithm>
#include <functional>
#include <string>

#include <glm/vec3.hpp>

#include "core/image/image_io.h"

namespace pbrt {

// The glyph of c as five rows of three characters ('#' set), or nullptr for a character the
// font lacks.
inline const char* labelGlyph(char c) {
    switch (c) {
        case '0':
            return "####.##.##.####";
        case '1':
            return ".#.##..#..#.###";
        case '2':
            return "###..#####..###";
        case '3':
            return "###..####..####";
        case '4':
            return "#.##.####..#..#";
        case '5':
            return "####..###..####";
        case '6':
            return "####..####.####";
        case '7':
            return "###..#..#..#..#";
        case '8':
            return "####.#####.####";
        case '9':
            return "####.####..####";
        case '.':
            return "............#..";
        case '+':
            return "....#.###.#....";
        case '-':
            return "......###......";
        case 'X':
            return "#.##.#.#.#.##.#";
        case 'Y':
            return "#.##.#.#..#..#.";
        case 'Z':
            return "###..#.#.#..###";
        case ' ':
            return "...............";
        default:
            return nullptr;
    }
}

// Width and height in pixels of text drawn `scale` pixels per font pixel (one column between
// characters, a one-pixel outline around all).
inline int labelWidth(const std::string& text, int scale) {
    return text.empty() ? 0 : (static_cast<int>(text.size()) * 4 - 1) * scale + 2;
}
inline int labelHeight(int scale) {
    return 5 * scale + 2;
}

// Draws text with its top-left corner (outline included) at (x, y), clipped to the image.
inline void drawLabel(RGBImage& image, const std::string& text, int x, int y, int scale,
                      const glm::vec3& ink = glm::vec3(1.0f),
                      const glm::vec3& outline = glm::vec3(0.0f)) {
    auto fontPixel = [&](int px, int py) {  // in font pixels, relative to the text
        if (px < 0 || py < 0 || py >= 5) return false;
        const size_t character = static_cast<size_t>(px / 4);
        const int column = px % 4;
        if (character >= text.size() || column == 3) return false;
        const char* glyph = labelGlyph(text[character]);
        return glyph && glyph[py * 3 + column] == '#';
    };
    const int w = labelWidth(text, scale), h = labelHeight(scale);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int px = x + i, py = y + j;
            if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
            auto inked = [&](int di, int dj) {
                const int fi = i - 1 + di, fj = j - 1 + dj;
                return fi >= 0 && fj >= 0 && fontPixel(fi / scale, fj / scale);
            };
            if (inked(0, 0)) {
                image.at(px, py) = ink;
            } else {
                bool near = false;
                for (int dj = -1; dj <= 1 && !near; ++dj)
                    for (int di = -1; di <= 1 && !near; ++di) near = inked(di, dj);
                if (near) image.at(px, py) = outline;
            }
        }
}

// A horizontal colour bar from 0 (left) to 1 (right) in the rectangle [x, x + w) x [y, y + h),
// with the labels 0, 0.5 and 1 under it; `colour` maps a fraction to its colour.
inline void drawColourBar(RGBImage& image, int x, int y, int w, int h, int scale,
                          const std::function<glm::vec3(double)>& colour) {
    for (int i = 0; i < w; ++i) {
        const glm::vec3 c = colour(w > 1 ? static_cast<double>(i) / (w - 1) : 0.0);
        for (int j = 0; j < h; ++j)
            if (x + i >= 0 && x + i < image.width && y + j >= 0 && y + j < image.height)
                image.at(x + i, y + j) = c;
    }
    const int below = y + h + 1;
    const struct {
        const char* text;
        double at;
    } ticks[] = {{"0", 0.0}, {"0.5", 0.5}, {"1", 1.0}};
    for (const auto& tick : ticks) {
        const int tw = labelWidth(tick.text, scale);
        const int centre = x + static_cast<int>(tick.at * (w - 1));
        const int left = std::clamp(centre - tw / 2, x - 1, x + w + 1 - tw);
        drawLabel(image, tick.text, left, below, scale);
    }
}

}  // namespace pbrt
