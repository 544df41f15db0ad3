// The Scene: world-space geometry plus an acceleration structure that is built only when
// something first asks for ray queries.
#pragma once

#include <memory>
#include <mutex>

#include "core/geometry/mesh.h"
#include "core/plugin/plugin.h"

namespace pbrt {

class Scene {
  public:
    // accelerator may be null when nothing will trace rays.
    Scene(Geometry geometry, std::unique_ptr<Accelerator> accelerator);

    const Geometry& geometry() const { return geometry_; }
    // Builds on first use (thread-safe); throws std::runtime_error if no accelerator was
    // configured (an integrator that said it needs no rays asked for them).
    const Accelerator& accelerator() const;
    bool acceleratorBuilt() const { return built_; }

  private:
    Geometry geometry_;
    mutable std::once_flag once_;
    std::unique_ptr<Accelerator> accelerator_;
    mutable bool built_ = false;
};

}  // namespace pbrt
