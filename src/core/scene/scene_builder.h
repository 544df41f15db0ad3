// The scene builder: the graphics state of pbrt, fed one directive at a time by the parser,
// producing a SceneDescription (plain data; nothing is created here).
//
// State, as pbrt-v2/v3 define it:
//   - two current transformation matrices (start and end of the shutter interval); the
//     transform directives post-multiply (CTM = CTM * M) the ones ActiveTransform selects;
//     Transform replaces, Identity resets; a non-finite result is an error;
//   - named coordinate systems ("world" at WorldBegin, "camera" = camera-to-world at Camera);
//   - the attribute state: current material and area light (indices into the description),
//     reverse orientation, inside/outside media, and the pbrt-v4 Attribute defaults per kind
//     (shape, light, material, medium, texture) that later entities of that kind receive;
//   - a block stack: AttributeBegin/End and ObjectBegin/End save and restore the CTMs, the
//     active-transform selection and the attribute state; TransformBegin/End only the CTMs and
//     the selection. Mismatched or unmatched ends are errors; blocks left open are warnings.
// Options given after WorldBegin and world directives given before it are accepted with a
// warning (pbrt makes them errors).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/runtime/error.h"
#include "core/scene/parser.h"
#include "core/scene/scene_description.h"

namespace pbrt {

class SceneBuilder : public ParserTarget {
  public:
    explicit SceneBuilder(Diagnostics& diag);

    const SceneDescription& description() const { return scene_; }
    // Moves the description out; the builder is then spent.
    SceneDescription takeDescription() { return std::move(scene_); }

    // The current transforms (for tests and tools).
    const Mat4& currentTransform(int which = 0) const { return ctm_[which].m; }

    void option(Param param, const SourceLocation& loc) override;
    void colorSpace(const std::string& name, const SourceLocation& loc) override;
    void camera(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void film(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void sampler(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void pixelFilter(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void accelerator(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void renderer(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void surfaceIntegrator(const std::string& directive, const std::string& type, ParamSet params,
                           const SourceLocation& loc) override;
    void volumeIntegrator(const std::string& type, ParamSet params,
                          const SourceLocation& loc) override;

    void identity(const SourceLocation& loc) override;
    void translate(const Vec3& delta, const SourceLocation& loc) override;
    void scale(const Vec3& s, const SourceLocation& loc) override;
    void rotate(double degrees, const Vec3& axis, const SourceLocation& loc) override;
    void lookAt(const Vec3& eye, const Vec3& look, const Vec3& up,
                const SourceLocation& loc) override;
    void concatTransform(const double m[16], const SourceLocation& loc) override;
    void transform(const double m[16], const SourceLocation& loc) override;
    void coordinateSystem(const StringArg& name, const SourceLocation& loc) override;
    void coordSysTransform(const StringArg& name, const SourceLocation& loc) override;
    void activeTransform(ActiveTransformMode mode, const SourceLocation& loc) override;
    void transformTimes(double start, double end, const SourceLocation& loc) override;
    void reverseOrientation(const SourceLocation& loc) override;

    void worldBegin(const SourceLocation& loc) override;
    void worldEnd(const SourceLocation& loc) override;
    void attributeBegin(const SourceLocation& loc) override;
    void attributeEnd(const SourceLocation& loc) override;
    void transformBegin(const SourceLocation& loc) override;
    void transformEnd(const SourceLocation& loc) override;
    void objectBegin(const StringArg& name, const SourceLocation& loc) override;
    void objectEnd(const SourceLocation& loc) override;
    void objectInstance(const StringArg& name, const SourceLocation& loc) override;

    void attribute(const StringArg& target, ParamSet params, const SourceLocation& loc) override;
    void shape(const std::string& type, ParamSet params, const SourceLocation& loc,
               const std::string& baseDirectory) override;
    void material(const std::string& type, ParamSet params, const SourceLocation& loc,
                  const std::string& baseDirectory) override;
    void makeNamedMaterial(const StringArg& name, ParamSet params, const SourceLocation& loc,
                           const std::string& baseDirectory) override;
    void namedMaterial(const StringArg& name, const SourceLocation& loc) override;
    void texture(const std::string& name, const std::string& valueType,
                 const std::string& className, ParamSet params, const SourceLocation& loc,
                 const std::string& baseDirectory) override;
    void lightSource(const std::string& type, ParamSet params, const SourceLocation& loc,
                     const std::string& baseDirectory) override;
    void areaLightSource(const std::string& type, ParamSet params, const SourceLocation& loc,
                         const std::string& baseDirectory) override;
    void volume(const std::string& type, ParamSet params, const SourceLocation& loc) override;
    void makeNamedMedium(const StringArg& name, ParamSet params,
                         const SourceLocation& loc) override;
    void mediumInterface(const std::string& inside, const std::string& outside,
                         const SourceLocation& loc) override;

    void endOfInput(const SourceLocation& loc) override;

  private:
    // Completes m (parameters with Attribute defaults, location) and stores it; its index.
    int addMaterial(MaterialDesc m, ParamSet params, const SourceLocation& loc,
                    const std::string& baseDirectory);
    struct AttributeState {
        int material = -1;
        int areaLight = -1;
        bool reverseOrientation = false;
        std::string insideMedium, outsideMedium;
        ParamSet shapeDefaults, lightDefaults, materialDefaults, mediumDefaults, textureDefaults;
    };
    enum class BlockKind { Attribute, Transform, Object };
    struct Block {
        BlockKind kind;
        SourceLocation location;
        std::array<TransformPair, 2> ctm;
        unsigned activeMask;
        AttributeState attributes;  // saved for Attribute and Object blocks
    };

    static const char* beginName(BlockKind kind);
    static const char* endName(BlockKind kind);
    // Applies f to each active CTM; a non-finite result is an error at loc.
    template <typename F>
    void updateTransforms(const SourceLocation& loc, const char* directive, F f);
    void setPlugin(PluginSpec& spec, const char* directive, const std::string& type,
                   ParamSet params, const SourceLocation& loc);
    void requireOptionsBlock(const char* directive, const SourceLocation& loc);
    void requireWorldBlock(const char* directive, const SourceLocation& loc);
    void pushBlock(BlockKind kind, const SourceLocation& loc);
    void popBlock(BlockKind kind, const char* directive, const SourceLocation& loc);
    void warnOpenBlocks();
    // A copy of params without "string type", whose value is returned (error if absent).
    static std::string takeType(const char* directive, const std::string& name, ParamSet* params,
                                const SourceLocation& loc);

    Diagnostics& diag_;
    SceneDescription scene_;
    std::array<TransformPair, 2> ctm_{};
    unsigned activeMask_ = 3;  // bit 0: start time, bit 1: end time
    AttributeState attributes_;
    std::vector<Block> blocks_;
    std::map<std::string, std::array<TransformPair, 2>> namedCoordinateSystems_;
    bool inObject_ = false;  // inside ObjectBegin/End
    std::string currentObject_;
    bool inWorld_ = false;
};

}  // namespace pbrt
