#include "core/plugin/scene.h"

#include <stdexcept>

#include "core/runtime/stats.h"

namespace pbrt {

Scene::Scene(Geometry geometry, std::unique_ptr<Accelerator> accelerator)
    : geometry_(std::move(geometry)), accelerator_(std::move(accelerator)) {}

const Accelerator& Scene::accelerator() const {
    std::call_once(once_, [this] {
        if (!accelerator_)
            throw std::runtime_error("ray queries requested but no accelerator was loaded");
        accelerator_->build(geometry_);
        built_ = true;
        Stats::instance().acceleratorBuilt = true;
    });
    return *accelerator_;
}

}  // namespace pbrt
