// Shared by the projective cameras: pbrt's screen window and thin-lens sampling.
#pragma once

#include <cmath>

#include <glm/vec2.hpp>

#include "core/plugin/plugin.h"

namespace pbrt {

struct ScreenWindow {
    double x0 = -1, x1 = 1, y0 = -1, y1 = 1;
    // Raster (continuous pixel) position to screen space; raster y grows downwards.
    glm::dvec2 fromRaster(double x, double y, const ImageGeometry& film) const {
        return {x0 + (x / film.xResolution) * (x1 - x0), y1 - (y / film.yResolution) * (y1 - y0)};
    }
};

// pbrt's rule: the window spans [-1,1] on the shorter image axis, [-aspect, aspect] on the
// longer. `frameaspectratio` (if given, > 0) overrides the film's aspect, and `screenwindow`
// (4 floats) overrides both. Reads those two parameters from the camera's table.
ScreenWindow computeScreenWindow(const PluginParams& params, const ImageGeometry& film);

// Uniform point on the unit disk from two uniforms (Shirley-Chiu concentric mapping).
glm::dvec2 concentricSampleDisk(double u, double v);

}  // namespace pbrt

namespace pbrt {
// A world-space ray from a camera-space origin and direction (direction normalized).
Ray cameraToWorldRay(const Mat4& cameraToWorld, const glm::dvec3& origin,
                     const glm::dvec3& direction);
}  // namespace pbrt

namespace pbrt {
// World-space rays through the hemicube texels of a face block (hemicube cameras). The frame is
// the camera's (local) or the world axes at the camera position (global).
void hemicubeRays(const Mat4& cameraToWorld, bool global, const SampleBlock& block, RayBlock& out);
}  // namespace pbrt

namespace pbrt {
// The seed's hemisphere mapping: theta = (pi/2) y/Ny, phi = 2 pi x/Nx,
// d = [sin theta cos phi, cos theta, sin theta sin phi] in the camera frame (global: world axes
// at the camera position).
glm::dvec3 hemisphereDirection(double x, double y, const ImageGeometry& film);
void hemisphereRays(const Mat4& cameraToWorld, bool global, const ImageGeometry& film,
                    const SampleBlock& block, RayBlock& out);
// The axis of a camera's frame along which the rule of core/geometry/surface_offset.h moves an
// eye off a surface: 1 (y) for a camera that looks around its up (hemisphere_camera), 2 (z, the
// view) for the other visibility cameras (hemicube and hemisphere, local and global); 0 for the
// image cameras (perspective, orthographic, environment), whose eye the rule leaves where the
// scene puts it.
int surfaceOffsetAxis(const CreateContext& context);

}  // namespace pbrt
