// The scene-file parser: tokens -> directives.
//
// The parser knows the syntax of every directive of pbrt-v1..v4 (which arguments it takes, how a
// parameter list "type name" value... is written) and turns each into one call on a
// ParserTarget. It keeps no graphics state: what a directive means is the target's business
// (SceneBuilder builds a SceneDescription). The parser itself handles Include and Import: it
// resolves the path against the directory of the including file, detects cycles and runaway
// nesting, and registers every file's text with SourceRegistry so that every location can show
// its source line.
//
// Parameter values are checked against their declared type here, at the value's location:
// numbers for numeric types (integral for "integer"), strings for "string"/"texture", true/false
// for "bool", numbers or strings for "spectrum"; numeric counts must be a multiple of the type's
// arity (3 for point3/rgb, 2 for point2).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/geometry/transform.h"
#include "core/runtime/error.h"
#include "core/scene/lexer.h"
#include "core/scene/params.h"
#include "core/scene/scene_description.h"

namespace pbrt {

// A string argument of a directive with where it was written (for errors about the name).
struct StringArg {
    std::string text;
    SourceLocation location;
};

enum class ActiveTransformMode { StartTime, EndTime, All };

// One call per directive. `loc` is the location of the directive's name; `baseDirectory` the
// directory of the file the directive was written in (for relative file names in parameters).
class ParserTarget {
  public:
    virtual ~ParserTarget() = default;

    // Options and rendering setup.
    virtual void option(Param param, const SourceLocation& loc) = 0;
    virtual void colorSpace(const std::string& name, const SourceLocation& loc) = 0;
    virtual void camera(const std::string& type, ParamSet params, const SourceLocation& loc) = 0;
    virtual void film(const std::string& type, ParamSet params, const SourceLocation& loc) = 0;
    virtual void sampler(const std::string& type, ParamSet params, const SourceLocation& loc) = 0;
    virtual void pixelFilter(const std::string& type, ParamSet params,
                             const SourceLocation& loc) = 0;
    virtual void accelerator(const std::string& type, ParamSet params,
                             const SourceLocation& loc) = 0;
    virtual void renderer(const std::string& type, ParamSet params, const SourceLocation& loc) = 0;
    // SurfaceIntegrator (v1/v2) and Integrator (v3/v4); `directive` says which was written.
    virtual void surfaceIntegrator(const std::string& directive, const std::string& type,
                                   ParamSet params, const SourceLocation& loc) = 0;
    virtual void volumeIntegrator(const std::string& type, ParamSet params,
                                  const SourceLocation& loc) = 0;

    // Transforms.
    virtual void identity(const SourceLocation& loc) = 0;
    virtual void translate(const Vec3& delta, const SourceLocation& loc) = 0;
    virtual void scale(const Vec3& s, const SourceLocation& loc) = 0;
    virtual void rotate(double degrees, const Vec3& axis, const SourceLocation& loc) = 0;
    virtual void lookAt(const Vec3& eye, const Vec3& look, const Vec3& up,
                        const SourceLocation& loc) = 0;
    // The 16 numbers in file order (see matrixFromPbrt).
    virtual void concatTransform(const double m[16], const SourceLocation& loc) = 0;
    virtual void transform(const double m[16], const SourceLocation& loc) = 0;
    virtual void coordinateSystem(const StringArg& name, const SourceLocation& loc) = 0;
    virtual void coordSysTransform(const StringArg& name, const SourceLocation& loc) = 0;
    virtual void activeTransform(ActiveTransformMode mode, const SourceLocation& loc) = 0;
    virtual void transformTimes(double start, double end, const SourceLocation& loc) = 0;
    virtual void reverseOrientation(const SourceLocation& loc) = 0;

    // Blocks.
    virtual void worldBegin(const SourceLocation& loc) = 0;
    virtual void worldEnd(const SourceLocation& loc) = 0;
    virtual void attributeBegin(const SourceLocation& loc) = 0;
    virtual void attributeEnd(const SourceLocation& loc) = 0;
    virtual void transformBegin(const SourceLocation& loc) = 0;
    virtual void transformEnd(const SourceLocation& loc) = 0;
    virtual void objectBegin(const StringArg& name, const SourceLocation& loc) = 0;
    virtual void objectEnd(const SourceLocation& loc) = 0;
    virtual void objectInstance(const StringArg& name, const SourceLocation& loc) = 0;

    // The world.
    // Attribute "shape"|"light"|"material"|"medium"|"texture" params (pbrt-v4).
    virtual void attribute(const StringArg& target, ParamSet params, const SourceLocation& loc) = 0;
    virtual void shape(const std::string& type, ParamSet params, const SourceLocation& loc,
                       const std::string& baseDirectory) = 0;
    virtual void material(const std::string& type, ParamSet params, const SourceLocation& loc,
                          const std::string& baseDirectory) = 0;
    virtual void makeNamedMaterial(const StringArg& name, ParamSet params,
                                   const SourceLocation& loc, const std::string& baseDirectory) = 0;
    virtual void namedMaterial(const StringArg& name, const SourceLocation& loc) = 0;
    virtual void texture(const std::string& name, const std::string& valueType,
                         const std::string& className, ParamSet params, const SourceLocation& loc,
                         const std::string& baseDirectory) = 0;
    virtual void lightSource(const std::string& type, ParamSet params, const SourceLocation& loc,
                             const std::string& baseDirectory) = 0;
    virtual void areaLightSource(const std::string& type, ParamSet params,
                                 const SourceLocation& loc, const std::string& baseDirectory) = 0;
    // v2 Volume "type" params (an anonymous medium region).
    virtual void volume(const std::string& type, ParamSet params, const SourceLocation& loc) = 0;
    virtual void makeNamedMedium(const StringArg& name, ParamSet params,
                                 const SourceLocation& loc) = 0;
    // With one name written, inside == outside == that name.
    virtual void mediumInterface(const std::string& inside, const std::string& outside,
                                 const SourceLocation& loc) = 0;

    // After the last file: `loc` is the end of the last file read.
    virtual void endOfInput(const SourceLocation& loc) = 0;
};

// Parses files and strings into a target. Several parse calls feed one target in order (as the
// files on pbrt's command line do); call finish() after the last.
class SceneParser {
  public:
    static constexpr int kMaxIncludeDepth = 64;

    SceneParser(ParserTarget& target, Diagnostics& diag);
    ~SceneParser();
    SceneParser(const SceneParser&) = delete;
    SceneParser& operator=(const SceneParser&) = delete;

    // Reads and parses a file (and what it includes). Throws SceneError.
    void parseFile(const std::string& path);
    // Parses text as if it were the file `name`; Includes resolve against baseDirectory.
    void parseString(const std::string& text, const std::string& name,
                     const std::string& baseDirectory = ".");
    // Tells the target the input is complete (open blocks are reported there).
    void finish();

    // Every scene file opened, as resolved, each once, in the order first opened.
    const std::vector<std::string>& filesRead() const;
    // Limits a single token's size (default Lexer::kDefaultMaxTokenLength); for tests.
    void setMaxTokenLength(size_t bytes);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Parses a scene file (and everything it Includes/Imports). Throws SceneError on bad input.
SceneDescription parseSceneFile(const std::string& path, Diagnostics& diag);
// Several files given on the command line, parsed in order into one description (as pbrt does).
SceneDescription parseSceneFiles(const std::vector<std::string>& paths, Diagnostics& diag);
// Parses text as if it were a file named `name` (Includes resolve against baseDirectory).
SceneDescription parseSceneString(const std::string& text, const std::string& name,
                                  Diagnostics& diag, const std::string& baseDirectory = ".");

// The directive names the parser knows, for suggestions and documentation.
const std::vector<std::string>& knownDirectives();

}  // namespace pbrt
