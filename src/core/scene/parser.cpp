#include "core/scene/parser.h"

#include "core/runtime/suggest.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <unordered_map>
#include <utility>

#include "core/scene/scene_builder.h"

namespace pbrt {

namespace fs = std::filesystem;

namespace {

enum class Directive {
    Accelerator,
    ActiveTransform,
    AreaLightSource,
    Attribute,
    AttributeBegin,
    AttributeEnd,
    Camera,
    ColorSpace,
    ConcatTransform,
    CoordinateSystem,
    CoordSysTransform,
    Film,
    Identity,
    Import,
    Include,
    Integrator,
    LightSource,
    LookAt,
    MakeNamedMaterial,
    MakeNamedMedium,
    Material,
    MediumInterface,
    NamedMaterial,
    ObjectBegin,
    ObjectEnd,
    ObjectInstance,
    Option,
    PixelFilter,
    Renderer,
    ReverseOrientation,
    Rotate,
    Sampler,
    Scale,
    SearchPath,
    Shape,
    SurfaceIntegrator,
    Texture,
    Transform,
    TransformBegin,
    TransformEnd,
    TransformTimes,
    Translate,
    Volume,
    VolumeIntegrator,
    WorldBegin,
    WorldEnd,
};

const std::vector<std::pair<std::string, Directive>>& directiveTable() {
    static const std::vector<std::pair<std::string, Directive>> table = {
        {"Accelerator", Directive::Accelerator},
        {"ActiveTransform", Directive::ActiveTransform},
        {"AreaLightSource", Directive::AreaLightSource},
        {"Attribute", Directive::Attribute},
        {"AttributeBegin", Directive::AttributeBegin},
        {"AttributeEnd", Directive::AttributeEnd},
        {"Camera", Directive::Camera},
        {"ColorSpace", Directive::ColorSpace},
        {"ConcatTransform", Directive::ConcatTransform},
        {"CoordinateSystem", Directive::CoordinateSystem},
        {"CoordSysTransform", Directive::CoordSysTransform},
        {"Film", Directive::Film},
        {"Identity", Directive::Identity},
        {"Import", Directive::Import},
        {"Include", Directive::Include},
        {"Integrator", Directive::Integrator},
        {"LightSource", Directive::LightSource},
        {"LookAt", Directive::LookAt},
        {"MakeNamedMaterial", Directive::MakeNamedMaterial},
        {"MakeNamedMedium", Directive::MakeNamedMedium},
        {"Material", Directive::Material},
        {"MediumInterface", Directive::MediumInterface},
        {"NamedMaterial", Directive::NamedMaterial},
        {"ObjectBegin", Directive::ObjectBegin},
        {"ObjectEnd", Directive::ObjectEnd},
        {"ObjectInstance", Directive::ObjectInstance},
        {"Option", Directive::Option},
        {"PixelFilter", Directive::PixelFilter},
        {"Renderer", Directive::Renderer},
        {"ReverseOrientation", Directive::ReverseOrientation},
        {"Rotate", Directive::Rotate},
        {"Sampler", Directive::Sampler},
        {"Scale", Directive::Scale},
        {"SearchPath", Directive::SearchPath},
        {"Shape", Directive::Shape},
        {"SurfaceIntegrator", Directive::SurfaceIntegrator},
        {"Texture", Directive::Texture},
        {"Transform", Directive::Transform},
        {"TransformBegin", Directive::TransformBegin},
        {"TransformEnd", Directive::TransformEnd},
        {"TransformTimes", Directive::TransformTimes},
        {"Translate", Directive::Translate},
        {"Volume", Directive::Volume},
        {"VolumeIntegrator", Directive::VolumeIntegrator},
        {"WorldBegin", Directive::WorldBegin},
        {"WorldEnd", Directive::WorldEnd},
    };
    return table;
}

std::optional<Directive> lookupDirective(std::string_view name) {
    static const std::unordered_map<std::string_view, Directive> map = [] {
        std::unordered_map<std::string_view, Directive> m;
        for (const auto& [spelling, d] : directiveTable()) m.emplace(spelling, d);
        return m;
    }();
    auto it = map.find(name);
    if (it == map.end()) return std::nullopt;
    return it->second;
}

std::string closestDirective(std::string_view name) {
    std::vector<std::string> names;
    for (const auto& entry : directiveTable()) names.emplace_back(entry.first);
    std::vector<std::string> close = closestNames(name, names, 1);
    return close.empty() ? std::string() : close[0];
}

constexpr size_t kMaxParamsPerDirective = 1024;

bool isIntegral(double v) {
    return std::isfinite(v) && std::floor(v) == v && v >= -2147483648.0 && v <= 2147483647.0;
}

std::string directoryOf(const std::string& path) {
    std::string dir = fs::path(path).parent_path().string();
    return dir.empty() ? std::string(".") : dir;
}

}  // namespace

const std::vector<std::string>& knownDirectives() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const auto& entry : directiveTable()) v.push_back(entry.first);
        return v;
    }();
    return names;
}

// ---------------------------------------------------------------------------------------------

struct SceneParser::Impl {
    struct Frame {
        Frame(const SourceFile* f, size_t maxToken, std::string base, std::string id)
            : file(f),
              lexer(f, maxToken),
              baseDirectory(std::move(base)),
              identity(std::move(id)) {}
        const SourceFile* file;
        Lexer lexer;
        std::string baseDirectory;
        std::string identity;  // canonical path, for cycle detection
        std::optional<Token> pending;
    };

    Impl(ParserTarget& t, Diagnostics& d) : target(t), diag(d) {}

    ParserTarget& target;
    Diagnostics& diag;
    std::vector<std::unique_ptr<Frame>> stack;
    std::vector<std::string> filesRead;
    std::set<std::string> filesSeen;
    std::unordered_map<std::string, const SourceFile*> loaded;  // resolved path -> text
    size_t maxTokenLength = Lexer::kDefaultMaxTokenLength;
    SourceLocation lastEnd;

    Frame& top() { return *stack.back(); }

    Token next() {
        Frame& f = top();
        if (f.pending) {
            Token t = std::move(*f.pending);
            f.pending.reset();
            return t;
        }
        return f.lexer.next();
    }
    const Token& peek() {
        Frame& f = top();
        if (!f.pending) f.pending = f.lexer.next();
        return *f.pending;
    }

    // Reads a whole file; nullptr (with errno-style reason) if it cannot be read.
    const SourceFile* load(const std::string& resolved, std::string* why) {
        auto it = loaded.find(resolved);
        if (it != loaded.end()) return it->second;
        std::error_code ec;
        if (fs::is_directory(resolved, ec)) {
            *why = "is a directory";
            return nullptr;
        }
        std::ifstream in(resolved, std::ios::binary);
        if (!in) {
            *why = std::strerror(errno);
            return nullptr;
        }
        std::string text;
        in.seekg(0, std::ios::end);
        std::streamoff size = in.tellg();
        if (size > 0) {
            text.resize(static_cast<size_t>(size));
            in.seekg(0, std::ios::beg);
            in.read(text.data(), size);
            if (in.gcount() != size) {
                *why = "read error";
                return nullptr;
            }
        }
        const SourceFile* file = SourceRegistry::instance().add(resolved, std::move(text));
        loaded.emplace(resolved, file);
        return file;
    }

    void noteFileRead(const std::string& path) {
        if (filesSeen.insert(path).second) filesRead.push_back(path);
    }

    static std::string identityOf(const std::string& path) {
        std::error_code ec;
        fs::path canonical = fs::weakly_canonical(fs::path(path), ec);
        if (ec) return fs::absolute(fs::path(path), ec).lexically_normal().string();
        return canonical.string();
    }

    void push(const SourceFile* file, std::string baseDirectory, std::string identity) {
        stack.push_back(std::make_unique<Frame>(file, maxTokenLength, std::move(baseDirectory),
                                                std::move(identity)));
    }

    void run() {
        struct Cleanup {
            std::vector<std::unique_ptr<Frame>>& s;
            ~Cleanup() { s.clear(); }
        } cleanup{stack};
        while (!stack.empty()) {
            Token t = next();
            if (t.kind == TokenKind::End) {
                lastEnd = t.location;
                stack.pop_back();
                continue;
            }
            if (t.kind != TokenKind::Identifier)
                throwSceneError(t.location, "expected a directive, found " + t.describe());
            directive(t);
        }
    }

    // --- argument helpers --------------------------------------------------------------------

    StringArg expectString(const Token& dir, const char* what) {
        Token t = next();
        if (t.kind != TokenKind::String)
            throwSceneError(t.kind == TokenKind::End ? dir.location : t.location,
                            std::string(dir.text) + ": expected " + what +
                                " (a quoted string), found " + t.describe());
        return {std::move(t.value), t.location};
    }

    // Exactly `count` bare numbers (Transform/ConcatTransform also accept them in brackets).
    void expectNumbers(const Token& dir, size_t count, double* out, bool bracketsAllowed) {
        std::optional<Token> open;
        if (bracketsAllowed && peek().kind == TokenKind::LeftBracket) open = next();
        size_t n = 0;
        SourceLocation extra;  // the first number beyond `count`
        while (peek().kind == TokenKind::Number) {
            Token t = next();
            if (n < count)
                out[n] = t.number;
            else if (n == count)
                extra = t.location;
            ++n;
        }
        auto countMessage = [&]() {
            return std::string(dir.text) + " needs " + std::to_string(count) + " numbers, got " +
                   std::to_string(n);
        };
        if (n > count) throwSceneError(extra, countMessage());
        if (open) {
            const Token& t = peek();
            if (t.kind != TokenKind::RightBracket) {
                if (n < count)
                    throwSceneError(open->location, countMessage() + " before " + t.describe());
                throwSceneError(open->location,
                                "unterminated array: expected ']', found " + t.describe());
            }
            next();
        }
        if (n < count) throwSceneError(dir.location, countMessage());
    }

    // "type name" -> type and name, or an error at the string.
    static void parseDeclaration(const Token& decl, ParamType* type, std::string* typeName,
                                 std::string* name) {
        std::string_view s = decl.value;
        auto isBlank = [](char c) { return c == ' ' || c == '\t'; };
        std::vector<std::string_view> words;
        size_t i = 0;
        while (i < s.size()) {
            while (i < s.size() && isBlank(s[i])) ++i;
            size_t start = i;
            while (i < s.size() && !isBlank(s[i])) ++i;
            if (i > start) words.push_back(s.substr(start, i - start));
        }
        if (words.size() != 2)
            throwSceneError(decl.location, "malformed parameter declaration \"" + decl.value +
                                               "\": expected \"type name\"");
        std::optional<ParamType> t = parseParamType(words[0]);
        if (!t)
            throwSceneError(decl.location, "unknown parameter type '" + std::string(words[0]) +
                                               "' in \"" + decl.value + "\"");
        *type = *t;
        typeName->assign(words[0]);
        name->assign(words[1]);
    }

    // Adds one value token to p, checking it against p's type.
    static void addValue(Param& p, const Token& v) {
        switch (p.type) {
            case ParamType::Bool: {
                std::string_view word;
                if (v.kind == TokenKind::String)
                    word = v.value;
                else if (v.kind == TokenKind::Identifier)
                    word = v.text;
                if (word == "true")
                    p.bools.push_back(true);
                else if (word == "false")
                    p.bools.push_back(false);
                else
                    throwSceneError(v.location, "parameter '" + p.declaration() +
                                                    "' takes true or false, not " + v.describe());
                return;
            }
            case ParamType::String:
            case ParamType::Texture:
                if (v.kind != TokenKind::String)
                    throwSceneError(v.location, "parameter '" + p.declaration() +
                                                    "' takes strings, not " + v.describe());
                p.strings.push_back(v.value);
                return;
            case ParamType::Spectrum:
                // Either numbers (wavelength-value pairs, or a constant) or names of
                // spectrum files / named spectra; not both.
                if (v.kind == TokenKind::String) {
                    if (!p.numbers.empty())
                        throwSceneError(v.location, "parameter '" + p.declaration() +
                                                        "' mixes numbers and strings");
                    p.strings.push_back(v.value);
                    return;
                }
                if (v.kind != TokenKind::Number)
                    throwSceneError(v.location, "parameter '" + p.declaration() +
                                                    "' takes numbers or a string, not " +
                                                    v.describe());
                if (!p.strings.empty())
                    throwSceneError(v.location, "parameter '" + p.declaration() +
                                                    "' mixes numbers and strings");
                p.numbers.push_back(v.number);
                return;
            case ParamType::Integer:
                if (v.kind == TokenKind::Number && !isIntegral(v.number))
                    throwSceneError(v.location, "parameter '" + p.declaration() + "' takes " +
                                                    "integers, not " + std::string(v.text));
                [[fallthrough]];
            default:
                if (v.kind != TokenKind::Number)
                    throwSceneError(v.location, "parameter '" + p.declaration() +
                                                    "' takes numbers, not " + v.describe());
                p.numbers.push_back(v.number);
                return;
        }
    }

    static bool isBoolWord(const Token& t) {
        return t.kind == TokenKind::Identifier && (t.text == "true" || t.text == "false");
    }

    // One "type name" value, the declaration string already read.
    Param readParam(const Token& decl) {
        Param p;
        parseDeclaration(decl, &p.type, &p.typeName, &p.name);
        p.location = decl.location;
        const Token& first = peek();
        if (first.kind == TokenKind::LeftBracket) {
            Token open = next();
            for (;;) {
                const Token& t = peek();
                if (t.kind == TokenKind::RightBracket) {
                    next();
                    break;
                }
                if (t.kind == TokenKind::Number) {
                    // The hot path: long arrays of numbers.
                    if (p.type != ParamType::Integer && p.type != ParamType::Spectrum &&
                        paramTypeIsNumeric(p.type)) {
                        p.numbers.push_back(t.number);
                        next();
                        continue;
                    }
                } else if (t.kind != TokenKind::String && !isBoolWord(t)) {
                    throwSceneError(open.location,
                                    "unterminated array: expected ']', found " + t.describe() +
                                        " at line " + std::to_string(t.location.line) +
                                        ", column " + std::to_string(t.location.column));
                }
                Token v = next();
                addValue(p, v);
            }
        } else if (first.kind == TokenKind::Number || first.kind == TokenKind::String ||
                   isBoolWord(first)) {
            Token v = next();
            addValue(p, v);
        } else {
            throwSceneError(
                first.kind == TokenKind::End ? decl.location : first.location,
                "parameter '" + p.declaration() + "' needs a value, found " + first.describe());
        }
        int arity = paramTypeArity(p.type);
        if (arity > 1 && p.numbers.size() % static_cast<size_t>(arity) != 0)
            throwSceneError(p.location, "parameter '" + p.declaration() + "' has " +
                                            std::to_string(p.numbers.size()) +
                                            " values, not a multiple of " + std::to_string(arity));
        return p;
    }

    ParamSet readParams() {
        ParamSet params;
        size_t count = 0;
        while (peek().kind == TokenKind::String) {
            Token decl = next();
            // Adding a parameter looks for one of the same name: bounded, so that a directive
            // with 200000 parameters is an error rather than minutes of comparisons.
            if (++count > kMaxParamsPerDirective)
                throwSceneError(decl.location, "more than " +
                                                   std::to_string(kMaxParamsPerDirective) +
                                                   " parameters in one directive");
            params.add(readParam(decl));
        }
        return params;
    }

    // --- Include ---------------------------------------------------------------------------

    void include(const Token& dir, const StringArg& file) {
        const Frame& cur = top();
        if (file.text.empty())
            throwSceneError(dir.location, std::string(dir.text) + ": cannot open '': no file name");
        fs::path p(file.text);
        std::string resolved = p.is_absolute()
                                   ? p.lexically_normal().string()
                                   : (fs::path(cur.baseDirectory) / p).lexically_normal().string();
        if (static_cast<int>(stack.size()) > kMaxIncludeDepth)
            throwSceneError(dir.location, std::string(dir.text) + " nested deeper than " +
                                              std::to_string(kMaxIncludeDepth) +
                                              " files (an include loop?)");
        std::string identity = identityOf(resolved);
        for (size_t i = 0; i < stack.size(); ++i) {
            if (stack[i]->identity != identity) continue;
            std::string chain;
            for (size_t j = i; j < stack.size(); ++j) chain += stack[j]->file->path + " -> ";
            chain += resolved;
            throwSceneError(dir.location, std::string(dir.text) + " cycle: " + chain);
        }
        std::string why;
        const SourceFile* text = load(resolved, &why);
        if (!text)
            // The path as resolved (relative to the including file); the caret shows it as typed.
            throwSceneError(dir.location,
                            std::string(dir.text) + ": cannot open '" + resolved + "': " + why);
        noteFileRead(resolved);
        push(text, directoryOf(resolved), std::move(identity));
    }

    // --- directives ------------------------------------------------------------------------

    void directive(const Token& dir) {
        std::optional<Directive> d = lookupDirective(dir.text);
        if (!d) {
            std::string message = "unknown directive '" + std::string(dir.text) + "'";
            std::string suggestion = closestDirective(dir.text);
            if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
            throwSceneError(dir.location, message);
        }
        const SourceLocation& loc = dir.location;
        ParserTarget& t = target;
        switch (*d) {
            case Directive::Accelerator: {
                StringArg type = expectString(dir, "the accelerator type");
                t.accelerator(type.text, readParams(), loc);
                break;
            }
            case Directive::ActiveTransform: {
                Token m = next();
                ActiveTransformMode mode;
                if (m.isIdentifier("StartTime"))
                    mode = ActiveTransformMode::StartTime;
                else if (m.isIdentifier("EndTime"))
                    mode = ActiveTransformMode::EndTime;
                else if (m.isIdentifier("All"))
                    mode = ActiveTransformMode::All;
                else
                    throwSceneError(
                        m.kind == TokenKind::End ? loc : m.location,
                        "ActiveTransform takes StartTime, EndTime or All, not " + m.describe());
                t.activeTransform(mode, loc);
                break;
            }
            case Directive::AreaLightSource: {
                StringArg type = expectString(dir, "the area light type");
                t.areaLightSource(type.text, readParams(), loc, top().baseDirectory);
                break;
            }
            case Directive::Attribute: {
                StringArg target = expectString(dir, "the attribute target");
                t.attribute(target, readParams(), loc);
                break;
            }
            case Directive::AttributeBegin:
                t.attributeBegin(loc);
                break;
            case Directive::AttributeEnd:
                t.attributeEnd(loc);
                break;
            case Directive::Camera: {
                StringArg type = expectString(dir, "the camera type");
                t.camera(type.text, readParams(), loc);
                break;
            }
            case Directive::ColorSpace:
                t.colorSpace(expectString(dir, "a name").text, loc);
                break;
            case Directive::ConcatTransform: {
                double m[16];
                expectNumbers(dir, 16, m, true);
                t.concatTransform(m, loc);
                break;
            }
            case Directive::CoordinateSystem:
                t.coordinateSystem(expectString(dir, "a name"), loc);
                break;
            case Directive::CoordSysTransform:
                t.coordSysTransform(expectString(dir, "a name"), loc);
                break;
            case Directive::Film: {
                StringArg type = expectString(dir, "the film type");
                t.film(type.text, readParams(), loc);
                break;
            }
            case Directive::Identity:
                t.identity(loc);
                break;
            case Directive::Import:
            case Directive::Include: {
                StringArg file = expectString(dir, "a file name");
                include(dir, file);
                break;
            }
            case Directive::Integrator: {
                StringArg type = expectString(dir, "the integrator type");
                t.surfaceIntegrator("Integrator", type.text, readParams(), loc);
                break;
            }
            case Directive::LightSource: {
                StringArg type = expectString(dir, "the light type");
                t.lightSource(type.text, readParams(), loc, top().baseDirectory);
                break;
            }
            case Directive::LookAt: {
                double v[9];
                expectNumbers(dir, 9, v, false);
                t.lookAt(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]), Vec3(v[6], v[7], v[8]),
                         loc);
                break;
            }
            case Directive::MakeNamedMaterial: {
                StringArg name = expectString(dir, "the material name");
                t.makeNamedMaterial(name, readParams(), loc, top().baseDirectory);
                break;
            }
            case Directive::MakeNamedMedium: {
                StringArg name = expectString(dir, "the medium name");
                t.makeNamedMedium(name, readParams(), loc);
                break;
            }
            case Directive::Material: {
                StringArg type = expectString(dir, "the material type");
                t.material(type.text, readParams(), loc, top().baseDirectory);
                break;
            }
            case Directive::MediumInterface: {
                StringArg inside = expectString(dir, "the inside medium name");
                std::string outside = inside.text;
                if (peek().kind == TokenKind::String) outside = next().value;
                t.mediumInterface(inside.text, outside, loc);
                break;
            }
            case Directive::NamedMaterial:
                t.namedMaterial(expectString(dir, "the material name"), loc);
                break;
            case Directive::ObjectBegin:
                t.objectBegin(expectString(dir, "the object name"), loc);
                break;
            case Directive::ObjectEnd:
                t.objectEnd(loc);
                break;
            case Directive::ObjectInstance:
                t.objectInstance(expectString(dir, "the object name"), loc);
                break;
            case Directive::Option: {
                Token decl = next();
                if (decl.kind != TokenKind::String)
                    throwSceneError(
                        decl.kind == TokenKind::End ? loc : decl.location,
                        "Option: expected \"type name\" value, found " + decl.describe());
                t.option(readParam(decl), loc);
                break;
            }
            case Directive::PixelFilter: {
                StringArg type = expectString(dir, "the filter type");
                t.pixelFilter(type.text, readParams(), loc);
                break;
            }
            case Directive::Renderer: {
                StringArg type = expectString(dir, "the renderer type");
                t.renderer(type.text, readParams(), loc);
                break;
            }
            case Directive::ReverseOrientation:
                t.reverseOrientation(loc);
                break;
            case Directive::Rotate: {
                double v[4];
                expectNumbers(dir, 4, v, false);
                t.rotate(v[0], Vec3(v[1], v[2], v[3]), loc);
                break;
            }
            case Directive::Sampler: {
                StringArg type = expectString(dir, "the sampler type");
                t.sampler(type.text, readParams(), loc);
                break;
            }
            case Directive::Scale: {
                double v[3];
                expectNumbers(dir, 3, v, false);
                t.scale(Vec3(v[0], v[1], v[2]), loc);
                break;
            }
            case Directive::SearchPath: {
                // pbrt-v1: where to look for plugins. Plugins are found by the loader here.
                expectString(dir, "a search path");
                diag.warning(loc, "SearchPath is ignored (plugins are found by the loader)");
                break;
            }
            case Directive::Shape: {
                StringArg type = expectString(dir, "the shape type");
                t.shape(type.text, readParams(), loc, top().baseDirectory);
                break;
            }
            case Directive::SurfaceIntegrator: {
                StringArg type = expectString(dir, "the integrator type");
                t.surfaceIntegrator("SurfaceIntegrator", type.text, readParams(), loc);
                break;
            }
            case Directive::Texture: {
                StringArg name = expectString(dir, "the texture name");
                StringArg valueType = expectString(dir, "the texture value type");
                StringArg className = expectString(dir, "the texture class");
                t.texture(name.text, valueType.text, className.text, readParams(), loc,
                          top().baseDirectory);
                break;
            }
            case Directive::Transform: {
                double m[16];
                expectNumbers(dir, 16, m, true);
                t.transform(m, loc);
                break;
            }
            case Directive::TransformBegin:
                t.transformBegin(loc);
                break;
            case Directive::TransformEnd:
                t.transformEnd(loc);
                break;
            case Directive::TransformTimes: {
                double v[2];
                expectNumbers(dir, 2, v, false);
                t.transformTimes(v[0], v[1], loc);
                break;
            }
            case Directive::Translate: {
                double v[3];
                expectNumbers(dir, 3, v, false);
                t.translate(Vec3(v[0], v[1], v[2]), loc);
                break;
            }
            case Directive::Volume: {
                StringArg type = expectString(dir, "the volume type");
                t.volume(type.text, readParams(), loc);
                break;
            }
            case Directive::VolumeIntegrator: {
                StringArg type = expectString(dir, "the integrator type");
                t.volumeIntegrator(type.text, readParams(), loc);
                break;
            }
            case Directive::WorldBegin:
                t.worldBegin(loc);
                break;
            case Directive::WorldEnd:
                t.worldEnd(loc);
                break;
        }
    }
};

// ---------------------------------------------------------------------------------------------

SceneParser::SceneParser(ParserTarget& target, Diagnostics& diag)
    : impl_(std::make_unique<Impl>(target, diag)) {}

SceneParser::~SceneParser() = default;

void SceneParser::parseFile(const std::string& givenPath) {
    std::string path = fs::path(givenPath).lexically_normal().string();
    if (path.empty()) path = givenPath;
    std::string why;
    const SourceFile* file = impl_->load(path, &why);
    if (!file)
        throwSceneError(SourceLocation(), "cannot open scene file '" + givenPath + "': " + why);
    impl_->noteFileRead(path);
    impl_->push(file, directoryOf(path), Impl::identityOf(path));
    impl_->run();
}

void SceneParser::parseString(const std::string& text, const std::string& name,
                              const std::string& baseDirectory) {
    const SourceFile* file = SourceRegistry::instance().add(name, text);
    impl_->push(file, baseDirectory.empty() ? std::string(".") : baseDirectory, "<string>" + name);
    impl_->run();
}

void SceneParser::finish() {
    impl_->target.endOfInput(impl_->lastEnd);
}

const std::vector<std::string>& SceneParser::filesRead() const {
    return impl_->filesRead;
}

void SceneParser::setMaxTokenLength(size_t bytes) {
    impl_->maxTokenLength = bytes;
}

// ---------------------------------------------------------------------------------------------

SceneDescription parseSceneFiles(const std::vector<std::string>& paths, Diagnostics& diag) {
    SceneBuilder builder(diag);
    SceneParser parser(builder, diag);
    for (const std::string& path : paths) parser.parseFile(path);
    parser.finish();
    SceneDescription scene = builder.takeDescription();
    scene.filesRead = parser.filesRead();
    return scene;
}

SceneDescription parseSceneFile(const std::string& path, Diagnostics& diag) {
    return parseSceneFiles({path}, diag);
}

SceneDescription parseSceneString(const std::string& text, const std::string& name,
                                  Diagnostics& diag, const std::string& baseDirectory) {
    SceneBuilder builder(diag);
    SceneParser parser(builder, diag);
    parser.parseString(text, name, baseDirectory);
    parser.finish();
    SceneDescription scene = builder.takeDescription();
    scene.filesRead = parser.filesRead();
    return scene;
}

}  // namespace pbrt
