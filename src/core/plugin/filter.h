// Pixel filters: how much a film sample counts towards the pixels around it.
//
// A film adds each sample to every pixel whose centre (x + 0.5, y + 0.5) lies within the
// filter's radius of it, weighted by weight(dx, dy) (dx, dy: from the sample to the pixel
// centre), and divides by the sum of the weights. The filters are pbrt's: box, triangle,
// gaussian, mitchell and sinc (Lanczos), all separable. Each has a parameter table (a
// PluginInfo of category Film with noun "pixel filter"), the single source of its checks and of
// its documentation; pbrt-v2/v3 write the radius as "xwidth"/"ywidth", pbrt-v4 as
// "xradius"/"yradius" (the same quantity; both are accepted).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/runtime/error.h"
#include "core/scene/scene_description.h"

namespace pbrt {

class PixelFilter {
  public:
    PixelFilter(std::string name, float xRadius, float yRadius)
        : name_(std::move(name)), xRadius_(xRadius), yRadius_(yRadius) {}
    virtual ~PixelFilter();

    const std::string& name() const { return name_; }
    float xRadius() const { return xRadius_; }
    float yRadius() const { return yRadius_; }

    // The weight of a sample at offset (dx, dy) from a pixel centre; 0 beyond the radius.
    float weight(float dx, float dy) const { return weightX(dx) * weightY(dy); }
    // The separable factors (every filter here is a product of two 1D profiles).
    float weightX(float dx) const { return dx < -xRadius_ || dx > xRadius_ ? 0 : profile(dx, 0); }
    float weightY(float dy) const { return dy < -yRadius_ || dy > yRadius_ ? 0 : profile(dy, 1); }

    // The default filter, a box of radius 0.5: each pixel averages the samples inside it.
    bool isPixelBox() const { return name_ == "box" && xRadius_ == 0.5f && yRadius_ == 0.5f; }

  protected:
    // The 1D profile along axis 0 (x) or 1 (y), for |d| <= that axis's radius.
    virtual float profile(float d, int axis) const = 0;
    float radius(int axis) const { return axis == 0 ? xRadius_ : yRadius_; }

  private:
    std::string name_;
    float xRadius_, yRadius_;
};

// The parameter tables of every filter, in name order (for docs and `--describe`).
const std::vector<const PluginInfo*>& pixelFilterTables();
const PluginInfo* findPixelFilterTable(const std::string& name);

// The scene's filter: its parameters checked against its table (checkParameters: unknown names
// warn, wrong types and bad values are located errors). Not given: the box of radius 0.5. An
// unknown name warns (with its location) and gives the default gaussian.
std::unique_ptr<PixelFilter> createPixelFilter(const PluginSpec& spec, Diagnostics& diagnostics);

}  // namespace pbrt
