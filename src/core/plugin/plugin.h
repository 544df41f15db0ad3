// Plugin interfaces, descriptions and the export macro.
//
// Every sampler, camera, surface integrator, film, renderer and accelerator is its own shared
// module, loaded by name at run time (see plugin_loader.h). A module exports one C symbol,
// pbrt_plugin_manifest, whose first two fields (ABI number and core version) are checked before
// anything else in it is touched. Each plugin declares a PluginInfo: category, name, one-line
// summary, parameter table, and what it provides to and requires of the other plugins. The
// parameter table is the single source of the plugin's parameter checking, of
// `pbrt --describe` and of docs/plugins.md.
//
// The integrator's unit of work is a frame (or a batch of frames, as it declares): it renders
// them into the film's frames, which are the only writers of files. An integrator that answers
// rays is a BlockIntegrator, one adaptor over the per-block chain (samplers yield blocks of
// samples, cameras turn them into rays, evaluate fills values, the film accumulates them); one
// that computes whole faces (OpenGL, beam tracing) hands the film beam samples directly.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "core/geometry/mesh.h"
#include "core/geometry/transform.h"
#include "core/plugin/capability.h"
#include "core/runtime/error.h"
#include "core/scene/params.h"
#include "core/scene/scene_description.h"
#include "core/version.h"

namespace pbrt {

class Scene;

enum class PluginCategory { Sampler, Camera, Integrator, Film, Renderer, Accelerator };
constexpr PluginCategory kAllCategories[] = {
    PluginCategory::Sampler, PluginCategory::Camera,   PluginCategory::Integrator,
    PluginCategory::Film,    PluginCategory::Renderer, PluginCategory::Accelerator};

// "sampler", "camera", "integrator", "film", "renderer", "accelerator" (module file names).
const char* categoryName(PluginCategory category);
// Human wording: "sampler", "camera", "surface integrator", ...
const char* categoryNoun(PluginCategory category);
// "a camera", "an accelerator": the noun with its article, for messages.
std::string categoryNounWithArticle(PluginCategory category);
// The directive that names a plugin of this category: "Sampler", "SurfaceIntegrator", ...
const char* categoryDirective(PluginCategory category);
std::optional<PluginCategory> parseCategory(std::string_view name);

// One row of a plugin's parameter table.
struct ParamSpec {
    std::string type;  // canonical type name: "integer", "float", "string", "point3", ...
    std::string name;
    std::string defaultValue;  // as text ("640", "0 1 0 1", "true"); "" = none
    std::string description;
    bool required = false;
};

// "The chosen plugin of `category` must provide `capability`"; advice says what to use instead.
struct Requirement {
    PluginCategory category;
    Capability capability;
    std::string advice;  // e.g. "use Sampler \"hemicube_sampler\""
};

struct PluginInfo {
    PluginCategory category;
    std::string name;
    std::string summary;  // one line
    std::vector<ParamSpec> params;
    std::vector<Capability> provides;       // capabilities offered to the other plugins
    std::vector<Requirement> requirements;  // checked by the loader before rendering
    std::string details;                    // optional longer text for the reference page
    // What messages call it where the category's noun does not fit: the shading tables
    // (lights, materials, textures, pixel filters) reuse this structure with "light", ...
    std::string noun;

    const char* nounText() const;  // noun, or categoryNoun(category)

    const ParamSpec* findParam(std::string_view name) const;
    bool providesCapability(Capability capability) const;
};

// A plugin's parameters, checked against its table. Getters take defaults from the table, so a
// default is written once. Asking for a name that is not in the table is a programming error
// (std::logic_error).
class PluginParams {
  public:
    PluginParams(const ParamSet& set, const PluginInfo& info, const SourceLocation& directive);

    int getInt(std::string_view name) const;
    double getFloat(std::string_view name) const;
    bool getBool(std::string_view name) const;
    std::string getString(std::string_view name) const;
    std::vector<int> getInts(std::string_view name) const;
    std::vector<double> getFloats(std::string_view name) const;
    std::vector<glm::dvec3> getPoint3s(std::string_view name) const;
    std::vector<glm::dvec3> getVector3s(std::string_view name) const;
    // A file (or the base name of a sequence's files) the plugin will write: not empty, and one
    // that can be created (its directory exists and is writable), else a scene error at the
    // parameter, so that a long run, and --check, find out before the first frame.
    std::string getOutputPath(std::string_view name) const;
    // getOutputPath for a vismap (or the base name of a sequence's vismaps): also refused when
    // it ends in an image format's extension, which would misname the file.
    std::string getVismapOutputPath(std::string_view name) const;
    bool has(std::string_view name) const;  // written in the scene (not defaulted)

    // Where the parameter was written, or the directive if it was not.
    SourceLocation locationOf(std::string_view name) const;
    [[noreturn]] void fail(std::string_view name, const std::string& message) const;
    const ParamSet& raw() const { return set_; }
    const SourceLocation& directiveLocation() const { return directive_; }
    const PluginInfo& info() const { return info_; }

  private:
    const ParamSpec& spec(std::string_view name) const;
    const ParamSet& set_;
    const PluginInfo& info_;
    SourceLocation directive_;
};

// ---------------------------------------------------------------------------------------------
// Data flowing through the pipeline.

// The film's pixel grid: full resolution and the pixel bounds actually rendered (crop window).
struct ImageGeometry {
    int xResolution = 0, yResolution = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) x [y0, y1)
};

// One frame of a render: a still image, or one camera placement of a sequence.
struct FrameContext {
    int index = 0;
    int count = 1;
    Mat4 cameraToWorld{1.0};
    std::string fileSuffix;  // inserted before the extension of output files ("" or ".12")
};

struct CameraSample {
    float imageX = 0, imageY = 0;  // continuous raster position
    float lensU = 0.5f, lensV = 0.5f;
    float time = 0;  // shutter time in [0,1]; the hemicube sampler stores the face here
    // Index of this sample among its pixel's samples (0 .. SampleBlock::samplesPerPixel - 1):
    // with the pixel, what a SampleStream (core/plugin/sampling.h) needs for the further
    // dimensions.
    uint32_t pixelSample = 0;
};

// How the integrator's further dimensions of a sample are drawn (see SampleStream).
enum class SampleSequence : uint8_t {
    Independent,     // uniform random numbers, hashed from pixel, sample and frame
    LowDiscrepancy,  // padded, scrambled (0,2)-sequences over the pixel's samples
};

// A block of samples: all of them fall in pixels [x0,x1) x [y0,y1), and blocks of one frame
// cover disjoint pixels, so films can accumulate blocks concurrently without locks.
struct SampleBlock {
    int index = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int face = -1;  // hemicube face, or -1
    // For face blocks: imageX/imageY are raster positions in a faceResolution^2 grid per face.
    int faceResolution = 0;
    // What the sampler tells the integrator about its sequence (SampleStream reads these).
    int samplesPerPixel = 1;
    SampleSequence sequence = SampleSequence::Independent;
    uint32_t seed = 0;  // the sampler's seed parameter, if it has one
    std::vector<CameraSample> samples;
};

struct RayBlock {
    std::vector<Ray> rays;       // one per sample
    std::vector<float> weights;  // 0 marks a sample with no ray (outside the camera's domain)
};

struct ValueBlock {
    std::vector<glm::vec3> values;  // one per sample
};

// The generalized (beam) sample: what an integrator found over a range of directions, as in
// beam tracing, instead of along one ray: one value per texel of the rectangle [x0, x1) x
// [y0, y1) of one face (face 0 of an image), row-major. Each value is the texel's visible
// fraction in [0, 1]: a binary map is the case of 0s and 1s, a coverage map (exact_visibility)
// carries fractions. A later payload (radiance, depth) adds values of the same shape.
struct BeamSample {
    int face = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::vector<float> values;  // (x1 - x0) * (y1 - y0)
};

// What an integrator knows of a whole frame in closed form (exact_visibility): the visible
// fraction of the frame's solid angle, and its cosine-weighted counterpart. NaN = not known.
struct FrameIntegrals {
    double visible = std::numeric_limits<double>::quiet_NaN();
    double cosineWeightedVisible = std::numeric_limits<double>::quiet_NaN();
};

// ---------------------------------------------------------------------------------------------
// Interfaces. Every plugin derives from one of these.

class Plugin {
  public:
    virtual ~Plugin();
};

class Sampler : public Plugin {
  public:
    // Called once before rendering, with the film's pixel grid.
    virtual void configure(const ImageGeometry& film) = 0;
    virtual int blockCount() const = 0;
    // Deterministic for (frame, block) and thread-safe: blocks may be generated in any order.
    virtual void generateBlock(int frame, int block, SampleBlock& out) const = 0;
    virtual int64_t samplesPerFrame() const = 0;
};

class Camera : public Plugin {
  public:
    // Rays in world space for every sample of the block, placed by frame.cameraToWorld.
    virtual void generateRays(const FrameContext& frame, const SampleBlock& block,
                              RayBlock& out) const = 0;
};

// The accumulation of one frame; blocks and beam samples arrive concurrently (disjoint texels).
class FilmFrame {
  public:
    virtual ~FilmFrame();
    virtual void addBlock(const SampleBlock& block, const ValueBlock& values) = 0;
    // Films that provide Capability::BeamSamples take whole faces (or blocks of texels) at once;
    // the others are never handed one (the loader pairs whole-face integrators with them only).
    virtual void addBeam(const BeamSample& beam);
    virtual void setIntegrals(const FrameIntegrals& /*integrals*/) {}
    // Writes the frame; returns the paths written (none for film_noop).
    virtual std::vector<std::string> write() = 0;
};

class Film : public Plugin {
  public:
    virtual ImageGeometry geometry() const = 0;
    virtual std::unique_ptr<FilmFrame> beginFrame(const FrameContext& frame) const = 0;
    // For --resume: the files the film writes for the frame (none by default), and whether one
    // left by an earlier run is complete and holds this frame (by default: it exists; files
    // are written atomically, so one that exists is whole). A frame is skipped when its film
    // names at least one file and every one is complete. The film is the only writer of frame
    // files, so it is their only judge.
    virtual std::vector<std::string> frameFiles(const FrameContext& /*frame*/) const { return {}; }
    virtual bool frameFileComplete(const std::string& path, const FrameContext& frame) const;
    // A sequence's run (core/pipeline/frame_scheduler.h): the frames [begin, end) are the run's
    // (its shard's part); then the frames it renders (after --resume), in order; at its end
    // (after the last frame, or a stop) the film writes what it still holds and returns those
    // files. A film that writes a file a frame needs none of them; a bundle writes its chunks
    // by them (core/vismap/bundle.h).
    virtual void beginRun(int64_t /*begin*/, int64_t /*end*/) {}
    virtual void willRender(const std::vector<int64_t>& /*frames*/) {}
    virtual std::vector<std::string> endRun() { return {}; }
};

// How the frames of an integrator may be scheduled (core/pipeline/frame_scheduler.h): several at
// once on different threads, or in order on one thread (a GL context lives on one), handed over in
// batches of up to batchSize frames (one GL target, one readback for the batch).
struct FrameScheduling {
    bool parallelFrames = true;
    int batchSize = 1;
};

class ProgressReporter;
// What an integrator renders its frames with besides the film: the scene and the other
// plugins of the chain (BlockIntegrator uses them; whole-face integrators need only the scene).
struct FrameWork {
    const Scene& scene;
    const Sampler& sampler;
    const Camera& camera;
    bool parallelBlocks = true;            // false when frames already run in parallel
    ProgressReporter* progress = nullptr;  // counts samples; may be null
};

class SurfaceIntegrator : public Plugin {
  public:
    // Whether the integrator traces rays (so the accelerator must be built).
    virtual bool needsRayQueries() const { return true; }
    virtual FrameScheduling scheduling() const { return {}; }
    // The unit of work: renders frames[k] into films[k] (begun by the caller, which writes them
    // afterwards), and counts what it computed in Stats (texelsComputed, facesRendered). With
    // scheduling().parallelFrames, called from several threads at once, one frame each.
    virtual void renderFrames(const FrameWork& work, const std::vector<FrameContext>& frames,
                              const std::vector<FilmFrame*>& films) = 0;
};

// The integrators that answer rays: one adaptor over the per-block chain. For each frame:
// preprocess, then for each of the sampler's blocks: sampler -> camera -> evaluate -> film.
class BlockIntegrator : public SurfaceIntegrator {
  public:
    // Per frame, before its blocks (the seed's preProcess).
    virtual void preprocess(const Scene& /*scene*/, const FrameContext& /*frame*/) {}
    // Fills out.values for every sample. Thread-safe.
    virtual void evaluate(const Scene& scene, const FrameContext& frame, const SampleBlock& block,
                          const RayBlock& rays, ValueBlock& out) const = 0;
    void renderFrames(const FrameWork& work, const std::vector<FrameContext>& frames,
                      const std::vector<FilmFrame*>& films) final;
};

struct Hit {
    float t = 0;
    int mesh = -1;      // Geometry::meshes index, or -1 for an exact quadric
    int quadric = -1;   // Geometry::quadrics index, or -1
    int triangle = -1;  // triangle within the mesh
};

class Accelerator : public Plugin {
  public:
    virtual void build(const Geometry& geometry) = 0;
    // blocked[i] = 1 if anything lies on rays[i] within (tMin, tMax). Thread-safe.
    virtual void occluded(const Ray* rays, size_t count, uint8_t* blocked) const = 0;
    // Closest hit within (tMin, tMax). Thread-safe.
    virtual bool intersect(const Ray& ray, Hit* hit) const = 0;
};

struct RenderJob;
class Renderer : public Plugin {
  public:
    virtual void render(RenderJob& job) = 0;
};

// What a factory gets besides its parameters.
struct CreateContext {
    Diagnostics& diagnostics;
    const SceneDescription& scene;
    ImageGeometry film;       // for cameras and samplers (valid once the film exists)
    Mat4 cameraToWorld{1.0};  // for cameras
    // The plugin chosen for each category (indexed by PluginCategory), known before any is
    // created, so a plugin can adapt to its partners' capabilities. Null where none is loaded.
    const PluginInfo* chosen[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};

    const PluginInfo* chosenIn(PluginCategory c) const { return chosen[static_cast<int>(c)]; }
    bool partnerProvides(PluginCategory c, Capability capability) const {
        const PluginInfo* info = chosenIn(c);
        return info && info->providesCapability(capability);
    }
};

// ---------------------------------------------------------------------------------------------
// Module manifest and export macro.

using PluginInfoFunction = const PluginInfo& (*)();
using PluginCreateFunction = std::unique_ptr<Plugin> (*)(const PluginParams&, const CreateContext&);

struct PluginManifest {
    // Checked first, before anything else is read: a mismatch is refused with both versions.
    int abiVersion;
    const char* coreVersion;
    PluginInfoFunction info;
    PluginCreateFunction create;
};

#define PBRT_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))
#define PBRT_PLUGIN_MANIFEST_SYMBOL "pbrt_plugin_manifest"

// Exports a plugin class with `static const PluginInfo& info()` and
// `static std::unique_ptr<Class> create(const PluginParams&, const CreateContext&)`.
#define PBRT_REGISTER_PLUGIN(Class)                                                  \
    PBRT_PLUGIN_EXPORT const ::pbrt::PluginManifest* pbrt_plugin_manifest() {        \
        static const ::pbrt::PluginManifest manifest = {                             \
            PBRT_PLUGIN_ABI, PBRT_VERSION_STRING, &Class::info,                      \
            [](const ::pbrt::PluginParams& p, const ::pbrt::CreateContext& c)        \
                -> std::unique_ptr<::pbrt::Plugin> { return Class::create(p, c); }}; \
        return &manifest;                                                            \
    }

}  // namespace pbrt
