#include "core/plugin/loader.h"

#include <algorithm>
#include <optional>

#include "core/runtime/stats.h"
#include "core/runtime/suggest.h"
#include "core/scene/shapes.h"

namespace pbrt {

namespace {

// pbrt names (v1 to v4) that this build does not implement, and what renders in their place.
// A name here never errors: old scenes keep working, with one warning naming the stand-in.
struct StandIn {
    PluginCategory category;
    const char* pbrtName;
    const char* standIn;
};
constexpr StandIn kStandIns[] = {
    {PluginCategory::Sampler, "paddedsobol", "lowdiscrepancy"},
    {PluginCategory::Sampler, "pmj02bn", "lowdiscrepancy"},
    {PluginCategory::Sampler, "bestcandidate", "lowdiscrepancy"},
    {PluginCategory::Sampler, "02sequence", "lowdiscrepancy"},
    {PluginCategory::Sampler, "maxmindist", "lowdiscrepancy"},
    {PluginCategory::Sampler, "adaptive", "random"},
    {PluginCategory::Sampler, "independent", "random"},
    {PluginCategory::Integrator, "volpath", "path"},
    {PluginCategory::Integrator, "bdpt", "path"},
    {PluginCategory::Integrator, "mlt", "path"},
    {PluginCategory::Integrator, "sppm", "path"},
    {PluginCategory::Integrator, "photonmap", "directlighting"},
    {PluginCategory::Integrator, "exphotonmap", "directlighting"},
    {PluginCategory::Integrator, "irradiancecache", "directlighting"},
    {PluginCategory::Integrator, "igi", "directlighting"},
    {PluginCategory::Integrator, "glossyprt", "directlighting"},
    {PluginCategory::Integrator, "useprobes", "directlighting"},
    {PluginCategory::Integrator, "dipolesubsurface", "directlighting"},
    {PluginCategory::Integrator, "simplepath", "path"},
    {PluginCategory::Integrator, "simplevolpath", "path"},
    {PluginCategory::Integrator, "lightpath", "path"},
    {PluginCategory::Integrator, "randomwalk", "path"},
    {PluginCategory::Integrator, "aov", "directlighting"},
    {PluginCategory::Film, "gbuffer", "image"},
    {PluginCategory::Film, "spectral", "image"},
    {PluginCategory::Accelerator, "bvh", "embree"},
    {PluginCategory::Accelerator, "kdtree", "embree"},
    {PluginCategory::Accelerator, "grid", "embree"},
    {PluginCategory::Renderer, "sampler", "still_renderer"},
    {PluginCategory::Renderer, "metropolis", "still_renderer"},
    {PluginCategory::Renderer, "createprobes", "still_renderer"},
    {PluginCategory::Renderer, "surfacepoints", "still_renderer"},
    {PluginCategory::Renderer, "aggregatetest", "still_renderer"},
    {PluginCategory::Camera, "realistic", "perspective"},
    {PluginCategory::Camera, "spherical", "environment"},
};

const char* standInFor(PluginCategory category, const std::string& name) {
    for (const StandIn& s : kStandIns)
        if (s.category == category && name == s.pbrtName) return s.standIn;
    return nullptr;
}

const PluginSpec& specOf(const SceneDescription& d, PluginCategory category) {
    switch (category) {
        case PluginCategory::Sampler:
            return d.sampler;
        case PluginCategory::Camera:
            return d.camera;
        case PluginCategory::Integrator:
            return d.surfaceIntegrator;
        case PluginCategory::Film:
            return d.film;
        case PluginCategory::Renderer:
            return d.renderer;
        case PluginCategory::Accelerator:
            return d.accelerator;
    }
    return d.film;
}

// Resolves the name, opens the module. Errors carry the directive's location. imageOutput: the
// film makes images (not vismaps), so an integrator name pbrt knows may fall back to one that
// shades.
// `specOverride` stands in for the scene's directive (a film the loader makes), `defaultName`
// for the category's default.
ResolvedPlugin resolve(const SceneDescription& d, PluginCategory category, PluginRegistry& registry,
                       Diagnostics& diag, bool imageOutput = false,
                       const PluginSpec* specOverride = nullptr,
                       const char* defaultName = nullptr) {
    const PluginSpec& spec = specOverride ? *specOverride : specOf(d, category);
    if (spec.name.empty() && spec.location.valid())
        throwSceneError(spec.location, categoryNounWithArticle(category) +
                                           " name must not be empty: name one, or leave the " +
                                           categoryDirective(category) +
                                           " directive out for the default");
    ResolvedPlugin r;
    r.category = category;
    r.spec = spec.given() ? &spec : nullptr;
    r.writtenName = spec.name;
    r.name = spec.given() ? spec.name : (defaultName ? defaultName : defaultPluginName(category));
    // An image of a scene with lights and no integrator is shaded as its pbrt would: direct
    // lighting (pbrt-v2) or path tracing (v3, v4). With no light, or a vismap film, the
    // visibility integrator (this renderer's own default) is the useful result.
    if (!spec.given() && category == PluginCategory::Integrator && imageOutput &&
        (!d.lights.empty() || !d.areaLights.empty()))
        r.name = guessPbrtVersion(d) >= 3 ? "path" : "directlighting";
    SourceLocation where = spec.given() ? spec.location : SourceLocation{};
    try {
        std::string path = registry.findModule(category, r.name);
        if (path.empty()) {
            if (const char* standIn = standInFor(category, r.name)) {
                diag.warning(where, std::string(categoryNoun(category)) + " '" + r.name +
                                        "' is not in this build; using '" + standIn +
                                        "' in its place");
                r.name = standIn;
            } else {
                // A name of another category written in the wrong directive?
                for (PluginCategory other : kAllCategories) {
                    if (other == category) continue;
                    if (!registry.findModule(other, r.name).empty() || standInFor(other, r.name)) {
                        throwSceneError(
                            where, "'" + r.name + "' is " + categoryNounWithArticle(other) +
                                       ", not " + categoryNounWithArticle(category) +
                                       ": name it with the " + categoryDirective(other) +
                                       " directive (" + categoryDirective(other) + " \"" + r.name +
                                       "\")");
                    }
                }
                // Any other integrator name renders by direct lighting (old scenes name many
                // integrators); a close name is suggested.
                if (category == PluginCategory::Integrator && imageOutput) {
                    std::string message = "unknown surface integrator '" + r.name + "'";
                    std::vector<std::string> close =
                        closestNames(r.name, registry.namesIn(category));
                    if (!close.empty()) message += " (did you mean " + quotedList(close) + "?)";
                    diag.warning(where, message + "; using 'directlighting' in its place");
                    r.name = "directlighting";
                }
            }
        }
        r.module = &registry.load(category, r.name);
    } catch (const PluginError& e) {
        throwSceneError(where, e.what());
    }
    return r;
}

template <typename T>
std::unique_ptr<T> create(const ResolvedPlugin& r, const CreateContext& context,
                          Diagnostics& diag) {
    static const ParamSet kEmpty;
    const ParamSet& params = r.spec ? r.spec->params : kEmpty;
    SourceLocation where = r.spec ? r.spec->location : SourceLocation{};
    checkParameters(params, *r.module->info, where, diag);
    PluginParams pluginParams(params, *r.module->info, where);
    std::unique_ptr<Plugin> plugin = r.module->manifest->create(pluginParams, context);
    if (!dynamic_cast<T*>(plugin.get()))
        throwSceneError(where, "module '" + r.module->path + "' does not implement a " +
                                   categoryNoun(r.category));
    return std::unique_ptr<T>(static_cast<T*>(plugin.release()));
}

void warnDescriptions(const SceneDescription& d, const ResolvedPlugin& integrator,
                      Diagnostics& diag) {
    if (integrator.module->info->providesCapability(Capability::Shading)) return;
    const std::string why =
        "kept as a description: surface integrator '" + integrator.name + "' does not shade";
    for (const MaterialDesc& m : d.materials)
        if (!m.type.empty() && m.type != "none" && m.type != "interface")
            diag.warningOnce("material:" + m.type, m.location,
                             "material '" + m.type + "' is " + why);
    for (const TextureDesc& t : d.textures)
        diag.warningOnce("texture:" + t.className, t.location,
                         "texture '" + t.className + "' is " + why);
    for (const LightDesc& l : d.lights)
        diag.warningOnce("light:" + l.type, l.location, "light '" + l.type + "' is " + why);
    for (const LightDesc& l : d.areaLights)
        diag.warningOnce("arealight:" + l.type, l.location,
                         "area light '" + l.type + "' is " + why);
    for (const MediumDesc& m : d.media)
        diag.warningOnce("medium:" + m.type, m.location,
                         "medium '" + m.type +
                             "' is kept as a description: volumes are not "
                             "simulated");
    if (d.volumeIntegrator.given())
        diag.warning(d.volumeIntegrator.location,
                     "volume integrator '" + d.volumeIntegrator.name +
                         "' is kept as a description: volumes are not simulated");
}

// ActiveTransform is parsed and kept (ShapeDesc::objectToWorldEnd); rendering uses the start
// transform. Said once, at the first thing that moves.
void warnMotion(const SceneDescription& d, Diagnostics& diag) {
    const SourceLocation* where = nullptr;
    if (d.camera.cameraToWorldEnd != d.camera.cameraToWorld) where = &d.camera.location;
    for (const ShapeDesc& s : d.shapes)
        if (!where && s.objectToWorldEnd != s.objectToWorld) where = &s.location;
    for (const auto& object : d.objects)
        for (const ShapeDesc& s : object.second)
            if (!where && s.objectToWorldEnd != s.objectToWorld) where = &s.location;
    if (where)
        diag.warning(*where,
                     "motion (ActiveTransform / TransformTimes) is not simulated: no motion "
                     "blur; everything is rendered at its start transform");
}

void warnUnusedShapeParameters(const SceneDescription& d, Diagnostics& diag) {
    auto check = [&](const ShapeDesc& s) {
        for (const Param* p : s.params.unused())
            diag.warningOnce(
                "unused:" + p->location.str() + p->name, p->location,
                "parameter '" + p->declaration() + "' is not used by shape '" + s.type + "'");
    };
    for (const ShapeDesc& s : d.shapes) check(s);
    for (const auto& object : d.objects) {
        const std::string& name = object.first;
        const std::vector<ShapeDesc>& shapes = object.second;
        bool instanced = std::any_of(d.instances.begin(), d.instances.end(),
                                     [&](const InstanceDesc& i) { return i.objectName == name; });
        if (!instanced) {
            // Never built, so its parameters were never read: say that once instead.
            if (!shapes.empty())
                diag.warning(shapes.front().location, "object '" + name +
                                                          "' is never instanced; its shapes "
                                                          "are not built");
            continue;
        }
        for (const ShapeDesc& s : shapes) check(s);
    }
}

// The output parameters of the seed's fast integrators (Capability::OutputSettings).
constexpr const char* kOutputSettings[] = {"filename", "xresolution", "yresolution"};

// The film that writes the frames of an integrator with its own output settings when the scene
// names film_noop (the seed's pairing): a hemicube_vismap film with the integrator's filename
// and resolution, written or defaulted, each at the integrator's location.
PluginSpec outputSettingsFilm(const ResolvedPlugin& film, const ResolvedPlugin& integrator) {
    PluginSpec spec;
    spec.name = "hemicube_vismap";
    spec.directive = "Film";
    spec.location = film.spec ? film.spec->location : SourceLocation{};
    static const ParamSet kEmpty;
    const ParamSet& written = integrator.spec ? integrator.spec->params : kEmpty;
    const SourceLocation at = integrator.spec ? integrator.spec->location : SourceLocation{};
    for (const char* name : kOutputSettings) {
        if (const Param* p = written.find(name)) {
            spec.params.add(*p);
            continue;
        }
        const ParamSpec* row = integrator.module->info->findParam(name);
        if (!row) continue;
        Param p;
        p.name = name;
        p.typeName = row->type;
        p.location = at;
        if (row->type == "string") {
            p.type = ParamType::String;
            p.strings = {row->defaultValue};
        } else {
            p.type = ParamType::Integer;
            p.numbers = {std::stod(row->defaultValue)};
        }
        spec.params.add(p);
    }
    return spec;
}

// With a film that writes its own files, an integrator's output settings would be ignored:
// refused at the parameter, naming the film's.
void refuseIgnoredOutputSettings(const ResolvedPlugin& film, const ResolvedPlugin& integrator) {
    if (!integrator.spec) return;
    for (const char* name : kOutputSettings) {
        const Param* p = integrator.spec->params.find(name);
        if (!p) continue;
        throwSceneError(p->location,
                        "surface integrator '" + integrator.name + "': '" + p->declaration() +
                            "' names the vismaps only with Film \"film_noop\"; film '" + film.name +
                            "' writes them from its own '" +
                            (std::string(name) == "filename" ? "string " : "integer ") + name +
                            "': give it to the film (or name Film \"film_noop\")");
    }
}

// A whole-face integrator uses no sampler: one the scene names with settings is told so.
void warnUnusedSampler(const ResolvedPlugin& sampler, const ResolvedPlugin& integrator,
                       Diagnostics& diag) {
    if (!sampler.spec) return;
    for (const Param& p : sampler.spec->params.params()) {
        const bool seedPairing = (p.name == "xresolution" || p.name == "yresolution") &&
                                 p.numbers.size() == 1 && p.numbers[0] == 1;
        if (seedPairing) continue;
        diag.warning(p.location, "sampler '" + sampler.name +
                                     "' is not used: surface integrator '" + integrator.name +
                                     "' renders whole faces (beam samples), so '" +
                                     p.declaration() + "' has no effect");
        return;
    }
}

}  // namespace

const char* defaultPluginName(PluginCategory category) {
    switch (category) {
        case PluginCategory::Sampler:
            return "stratified";
        case PluginCategory::Camera:
            return "perspective";
        case PluginCategory::Integrator:
            return "visibility";
        case PluginCategory::Film:
            return "image";
        case PluginCategory::Renderer:
            return "still_renderer";
        case PluginCategory::Accelerator:
            return "embree";
    }
    return "";
}

int guessPbrtVersion(const SceneDescription& d) {
    static const char* const kV4Materials[] = {
        "diffuse",         "coateddiffuse",  "conductor",           "dielectric",
        "coatedconductor", "thindielectric", "diffusetransmission", "measured_v4"};
    if (!d.colorSpace.empty() || !d.options.empty()) return 4;
    if (d.film.given() &&
        (d.film.name == "rgb" || d.film.name == "gbuffer" || d.film.name == "spectral"))
        return 4;
    for (const MaterialDesc& m : d.materials)
        for (const char* v4 : kV4Materials)
            if (m.type == v4) return 4;
    for (const LightDesc& l : d.areaLights)
        if (l.type == "diffuse") return 4;
    if (d.surfaceIntegrator.given() && d.surfaceIntegrator.directive == "Integrator") return 3;
    return 2;
}

const ResolvedPlugin* LoadedScene::find(PluginCategory category) const {
    for (const ResolvedPlugin& r : resolved)
        if (r.category == category) return &r;
    return nullptr;
}

void checkParameters(const ParamSet& params, const PluginInfo& info,
                     const SourceLocation& directive, Diagnostics& diagnostics) {
    std::vector<std::string> known;
    for (const ParamSpec& s : info.params) known.push_back(s.name);
    for (const Param& p : params.params()) {
        const ParamSpec* s = info.findParam(p.name);
        if (!s) {
            std::string message = "parameter '" + p.declaration() + "' is not used by " +
                                  info.nounText() + " '" + info.name + "'";
            std::vector<std::string> close = closestNames(p.name, known);
            if (!close.empty()) message += "; did you mean " + quotedList(close) + "?";
            diagnostics.warning(p.location, message);
            p.used = true;  // reported once, here
            continue;
        }
        std::string written = paramTypeName(p.type);
        const bool spectral = p.type == ParamType::RGB || p.type == ParamType::XYZ ||
                              p.type == ParamType::Blackbody || p.type == ParamType::Spectrum;
        // "float texture" and "spectrum texture" (materials) take a value or a named texture.
        bool compatible =
            written == s->type || (s->type == "float" && written == "integer") ||
            (s->type == "string" && written == "texture") ||
            (s->type == "spectrum" && (spectral || written == "float" || written == "integer")) ||
            (s->type == "spectrum texture" &&
             (spectral || written == "texture" || written == "float" || written == "integer")) ||
            (s->type == "float texture" &&
             (written == "float" || written == "integer" || written == "texture"));
        if (!compatible)
            throwSceneError(p.location, "parameter '" + p.declaration() + "' of " +
                                            info.nounText() + " '" + info.name + "' must be '" +
                                            s->type + " " + s->name + "'");
    }
    for (const ParamSpec& s : info.params)
        if (s.required && !params.has(s.name))
            throwSceneError(directive, std::string(info.nounText()) + " '" + info.name +
                                           "' needs parameter '" + s.type + " " + s.name + "' (" +
                                           s.description + ")");
}

std::vector<std::string> compatibilityConflicts(const std::vector<ResolvedPlugin>& plugins) {
    std::vector<std::string> conflicts;
    // A whole-face integrator uses no sampler: what the sampler needs or is needed for is moot.
    bool wholeFaces = false;
    for (const ResolvedPlugin& r : plugins)
        wholeFaces = wholeFaces || (r.category == PluginCategory::Integrator &&
                                    r.module->info->providesCapability(Capability::WholeFaces));
    for (const ResolvedPlugin& r : plugins) {
        if (wholeFaces && r.category == PluginCategory::Sampler) continue;
        for (const Requirement& req : r.module->info->requirements) {
            if (wholeFaces && req.category == PluginCategory::Sampler) continue;
            const ResolvedPlugin* other = nullptr;
            for (const ResolvedPlugin& o : plugins)
                if (o.category == req.category) other = &o;
            if (!other) continue;  // category not loaded (e.g. no accelerator without rays)
            if (other->module->info->providesCapability(req.capability)) continue;
            std::string message = std::string(categoryNoun(r.category)) + " '" + r.name +
                                  "' needs " + categoryNounWithArticle(req.category) +
                                  " that provides '" + capabilityName(req.capability) + "', but " +
                                  categoryNoun(req.category) + " '" + other->name + "' does not; " +
                                  req.advice;
            SourceLocation where = r.spec
                                       ? r.spec->location
                                       : (other->spec ? other->spec->location : SourceLocation{});
            conflicts.push_back(formatDiagnostic(Severity::Error, where, message));
        }
    }
    return conflicts;
}

LoadedScene loadScene(const SceneDescription& d, PluginRegistry& registry, Diagnostics& diag) {
    LoadedScene out;
    for (PluginCategory c : {PluginCategory::Film, PluginCategory::Sampler, PluginCategory::Camera,
                             PluginCategory::Integrator, PluginCategory::Renderer}) {
        const bool imageOutput =
            !out.resolved.empty() &&
            !out.resolved[0].module->info->providesCapability(Capability::VismapOutput);
        out.resolved.push_back(resolve(d, c, registry, diag, imageOutput));
    }

    const ResolvedPlugin integrator = out.resolved[3];
    const PluginInfo& integratorInfo = *integrator.module->info;
    // A hemicube camera's default sampler is the hemicube sampler (the one it works with).
    if (!d.sampler.given() &&
        out.resolved[2].module->info->providesCapability(Capability::HemicubeRays))
        out.resolved[1] =
            resolve(d, PluginCategory::Sampler, registry, diag, false, nullptr, "hemicube_sampler");
    if (integratorInfo.providesCapability(Capability::WholeFaces) && d.sampler.given())
        warnUnusedSampler(out.resolved[1], integrator, diag);
    // An integrator with the seed's output settings and film_noop: the frames are written by a
    // hemicube_vismap film made from the integrator's settings (film_noop's own parameters are
    // still checked: each is refused, naming the integrator's).
    if (integratorInfo.providesCapability(Capability::OutputSettings)) {
        if (out.resolved[0].module->info->providesCapability(Capability::NoOutput)) {
            CreateContext noopContext{diag, d, {}, d.camera.cameraToWorld};
            for (const ResolvedPlugin& r : out.resolved)
                noopContext.chosen[static_cast<int>(r.category)] = r.module->info;
            create<Film>(out.resolved[0], noopContext, diag);
            out.filmStandIn =
                std::make_unique<PluginSpec>(outputSettingsFilm(out.resolved[0], integrator));
            out.resolved[0] =
                resolve(d, PluginCategory::Film, registry, diag, false, out.filmStandIn.get());
        } else {
            refuseIgnoredOutputSettings(out.resolved[0], integrator);
        }
    }

    // The accelerator is opened only if the scene names one or the integrator traces rays.
    bool needsRays = false;
    for (const Requirement& req : integrator.module->info->requirements)
        needsRays = needsRays || req.category == PluginCategory::Accelerator;
    if (needsRays || d.accelerator.given())
        out.resolved.push_back(resolve(d, PluginCategory::Accelerator, registry, diag));

    std::vector<std::string> conflicts = compatibilityConflicts(out.resolved);
    if (!conflicts.empty()) {
        std::string all;
        for (const std::string& c : conflicts) all += (all.empty() ? "" : "\n") + c;
        throw SceneError(SourceLocation{}, all, all);
    }

    CreateContext context{diag, d, {}, d.camera.cameraToWorld};
    for (const ResolvedPlugin& r : out.resolved)
        context.chosen[static_cast<int>(r.category)] = r.module->info;
    try {
        out.film = create<Film>(out.resolved[0], context, diag);
    } catch (const SceneError& e) {
        // The settings are the integrator's: a message that names the film names it instead.
        const std::string film = out.resolved[0].name + ": ";
        if (!out.filmStandIn || e.message().rfind(film, 0) != 0) throw;
        throwSceneError(e.location(), "surface integrator '" + integrator.name +
                                          "' (the vismaps its settings name with film_noop): " +
                                          e.message().substr(film.size()));
    }
    context.film = out.film->geometry();
    out.sampler = create<Sampler>(out.resolved[1], context, diag);
    out.sampler->configure(context.film);
    out.camera = create<Camera>(out.resolved[2], context, diag);
    out.integrator = create<SurfaceIntegrator>(out.resolved[3], context, diag);
    out.renderer = create<Renderer>(out.resolved[4], context, diag);
    std::unique_ptr<Accelerator> accelerator;
    if (const ResolvedPlugin* a = out.find(PluginCategory::Accelerator))
        accelerator = create<Accelerator>(*a, context, diag);
    out.cameraToWorld = d.camera.cameraToWorld;

    warnDescriptions(d, integrator, diag);
    warnMotion(d, diag);

    std::vector<std::string> files;
    Geometry geometry = buildGeometry(d, diag, &files);
    for (const std::string& f : files) Stats::instance().addFileRead(f);
    warnUnusedShapeParameters(d, diag);

    // Created now (so its parameters are checked), built only if an integrator asks for rays.
    if (!out.integrator->needsRayQueries()) accelerator.reset();
    out.scene = std::make_unique<Scene>(std::move(geometry), std::move(accelerator));
    return out;
}

}  // namespace pbrt
