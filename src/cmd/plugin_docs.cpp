#include "plugin_docs.h"

#include <algorithm>
#include <sstream>

#include "core/plugin/filter.h"
#include "core/scene/shapes.h"
#include "shading/light.h"
#include "shading/material.h"
#include "shading/texture.h"

namespace pbrt {

namespace {
std::string joined(const std::vector<Capability>& items) {
    std::string out;
    for (Capability c : items) out += (out.empty() ? "" : ", ") + std::string(capabilityName(c));
    return out;
}

// The directive that names it: the core's and the shading library's tables (pixel filters,
// lights, materials, textures) carry a noun instead of a plugin category of their own.
std::string directiveOf(const PluginInfo& info) {
    if (info.noun == "pixel filter") return "PixelFilter";
    if (info.noun == "light") return info.name == "area" ? "AreaLightSource" : "LightSource";
    if (info.noun == "material") return "Material";
    if (info.noun == "texture") return "Texture \"NAME\" \"float|spectrum\"";
    return categoryDirective(info.category);
}

// The tables that are not modules, in the order docs/plugins.md lists them.
struct BuiltinTables {
    const char* heading;
    const std::vector<const PluginInfo*>& tables;
};
std::vector<BuiltinTables> builtinTables() {
    return {{"PixelFilter", pixelFilterTables()},
            {"LightSource", lightTables()},
            {"Material", materialTables()},
            {"Texture", textureTables()}};
}

constexpr const char* kShapeSummary =
    "A shape built into the core; its parameters are listed in docs/scene-format.md (Shapes).";
constexpr const char* kUnrenderedShapeSummary =
    "A pbrt shape this build does not render: kept as a description, with one warning.";

void parameterTable(std::ostringstream& out, const PluginInfo& p) {
    if (p.params.empty()) return;
    out << "\n| parameter | default | meaning |\n|---|---|---|\n";
    for (const ParamSpec& s : p.params)
        out << "| `" << s.type << " " << s.name << "` | "
            << (s.required               ? "required"
                : s.defaultValue.empty() ? "—"
                                         : s.defaultValue)
            << " | " << s.description << " |\n";
}
}  // namespace

std::string describePlugin(const PluginInfo& info) {
    std::ostringstream out;
    out << directiveOf(info) << " \"" << info.name << "\"\n  " << info.summary << "\n";
    if (!info.details.empty()) out << "\n  " << info.details << "\n";
    if (info.params.empty()) {
        out << "\n  (no parameters)\n";
    } else {
        out << "\n  parameters:\n";
        for (const ParamSpec& p : info.params) {
            out << "    \"" << p.type << " " << p.name << "\"";
            if (p.required)
                out << "  (required)";
            else if (!p.defaultValue.empty())
                out << "  default " << p.defaultValue;
            out << "\n        " << p.description << "\n";
        }
    }
    if (!info.provides.empty()) out << "\n  provides: " << joined(info.provides) << "\n";
    for (const Requirement& r : info.requirements)
        out << "  requires: " << categoryNounWithArticle(r.category) << " providing '"
            << capabilityName(r.capability) << "' (" << r.advice << ")\n";
    return out.str();
}

std::string describeAnything(const std::vector<const PluginInfo*>& plugins,
                             const std::string& name) {
    std::vector<const PluginInfo*> matches;
    for (const PluginInfo* p : plugins)
        if (p->name == name) matches.push_back(p);
    for (const BuiltinTables& b : builtinTables())
        for (const PluginInfo* p : b.tables)
            if (p->name == name) matches.push_back(p);
    std::string out;
    auto add = [&out](const std::string& text) { out += (out.empty() ? "" : "\n") + text; };
    for (const PluginInfo* p : matches) add(describePlugin(*p));
    for (const std::string& type : renderedShapeTypes())
        if (type == name) add("Shape \"" + name + "\"\n  " + kShapeSummary + "\n");
    for (const std::string& type : unrenderedShapeTypes())
        if (type == name) add("Shape \"" + name + "\"\n  " + kUnrenderedShapeSummary + "\n");
    return out;
}

std::vector<std::string> describableNames(const std::vector<const PluginInfo*>& plugins) {
    std::vector<std::string> names;
    names.reserve(plugins.size());
    for (const PluginInfo* p : plugins) names.push_back(p->name);
    for (const BuiltinTables& b : builtinTables())
        for (const PluginInfo* p : b.tables) names.push_back(p->name);
    for (const std::string& type : renderedShapeTypes()) names.push_back(type);
    for (const std::string& type : unrenderedShapeTypes()) names.push_back(type);
    return names;
}

std::string listPlugins(const std::vector<const PluginInfo*>& plugins) {
    struct Row {
        std::string name, summary;
    };
    std::vector<std::pair<std::string, std::vector<Row>>> sections;
    for (PluginCategory c : kAllCategories) {
        sections.push_back({categoryDirective(c), {}});
        for (const PluginInfo* p : plugins)
            if (p->category == c) sections.back().second.push_back({p->name, p->summary});
    }
    for (const BuiltinTables& b : builtinTables()) {
        sections.push_back({std::string(b.heading) + " (built in)", {}});
        for (const PluginInfo* p : b.tables)
            sections.back().second.push_back({p->name, p->summary});
    }
    sections.push_back({"Shape (built in)", {}});
    for (const std::string& type : renderedShapeTypes())
        sections.back().second.push_back({type, kShapeSummary});
    for (const std::string& type : unrenderedShapeTypes())
        sections.back().second.push_back({type, kUnrenderedShapeSummary});
    // One column for the names, two spaces wider than the longest, so none runs into its
    // summary.
    size_t width = 0;
    for (const auto& section : sections)
        for (const Row& r : section.second) width = std::max(width, r.name.size());
    std::ostringstream out;
    for (const auto& section : sections) {
        out << section.first << ":\n";
        for (const Row& r : section.second)
            out << "  " << r.name << std::string(width + 2 - r.name.size(), ' ') << r.summary
                << "\n";
    }
    out << "\npbrt --describe NAME prints a plugin's parameters (docs/plugins.md has them all).\n";
    return out.str();
}

std::string pluginReferenceMarkdown(const std::vector<const PluginInfo*>& plugins) {
    std::ostringstream out;
    out << "# Plugin reference\n\n"
        << "Generated by `build/bin/pbrt --plugin-reference` from each plugin's own parameter "
           "table, the same table that checks a scene's parameters. Do not edit by hand; "
           "`scripts/update-plugin-docs.sh` regenerates it and a test checks it is current.\n\n"
        << "A parameter a plugin does not declare draws a warning; a declared one given with "
           "another type is an error. `provides` and `requires` drive the compatibility check "
           "that runs before rendering.\n";
    for (PluginCategory c : kAllCategories) {
        out << "\n## " << categoryDirective(c) << "\n";
        for (const PluginInfo* p : plugins) {
            if (p->category != c) continue;
            out << "\n### `" << p->name << "`\n\n" << p->summary << "\n";
            if (!p->details.empty()) out << "\n" << p->details << "\n";
            out << "\n```\n" << categoryDirective(c) << " \"" << p->name << "\"\n```\n";
            parameterTable(out, *p);
            if (!p->provides.empty()) out << "\nProvides: " << joined(p->provides) << ".\n";
            for (const Requirement& r : p->requirements)
                out << "\nRequires " << categoryNounWithArticle(r.category) << " providing `"
                    << capabilityName(r.capability) << "` (" << r.advice << ").\n";
        }
    }
    out << "\n## Pixel filters\n\n"
        << "`PixelFilter` chooses how films `image` and `rgb` weigh each sample: a sample counts "
           "towards every pixel whose centre lies within the filter's radius, with the filter's "
           "weight, and a pixel is its weighted sum over the sum of its weights. Without a "
           "`PixelFilter` a pixel is the average of its own samples (the box of radius 0.5). "
           "pbrt-v2/v3 write the radius as `xwidth`/`ywidth`, pbrt-v4 as `xradius`/`yradius`; "
           "both are accepted. An unknown filter name draws a warning and the gaussian. The "
           "other films ignore the filter. Filters are part of the core, not modules.\n";
    for (const PluginInfo* p : pixelFilterTables()) {
        out << "\n### `" << p->name << "`\n\n" << p->summary << "\n";
        if (!p->details.empty()) out << "\n" << p->details << "\n";
        out << "\n```\nPixelFilter \"" << p->name << "\"\n```\n";
        parameterTable(out, *p);
    }
    struct ShadingSection {
        const char* title;
        const char* directive;
        const char* text;
        const std::vector<const PluginInfo*>& tables;
    };
    const ShadingSection sections[] = {
        {"Lights", "LightSource",
         "Built only when the surface integrator shades (directlighting, path, whitted): a "
         "visibility run keeps them as descriptions and opens none of their files. Every light "
         "takes `float scale`. `AreaLightSource \"area\"` (pbrt-v4: `\"diffuse\"`) makes the "
         "shapes after it in its attribute block emit.",
         lightTables()},
        {"Materials", "Material",
         "Built only when the surface integrator shades. `spectrum texture` parameters take an "
         "`rgb`/`color`, `spectrum` (wavelength-value pairs, a .spd file or a pbrt-v4 named "
         "spectrum), `blackbody` or `xyz` value, a grey `float`, or `texture` naming a texture; "
         "`float texture` ones a number or a float texture. Any other pbrt material (measured, "
         "substrate, uber, translucent, ...) renders as matte with one warning; `interface` "
         "and `none` are no surface.",
         materialTables()},
        {"Textures", "Texture \"name\" \"spectrum\"",
         "Float and spectrum (`color`) textures of these classes; any other class is the "
         "constant 1 with one warning. Texture coordinates: the shape's `uv` (triangle meshes "
         "without uv use pbrt's (0,0), (1,0), (1,1) per triangle).",
         textureTables()},
    };
    for (const ShadingSection& section : sections) {
        out << "\n## " << section.title << "\n\n" << section.text << "\n";
        for (const PluginInfo* p : section.tables) {
            out << "\n### `" << p->name << "`\n\n" << p->summary << "\n";
            if (!p->details.empty()) out << "\n" << p->details << "\n";
            out << "\n```\n" << directiveOf(*p) << " \"" << p->name << "\"\n```\n";
            parameterTable(out, *p);
        }
    }
    return out.str();
}

std::vector<const PluginInfo*> loadAllPlugins(PluginRegistry& registry,
                                              std::vector<std::string>* problems) {
    std::vector<const PluginInfo*> out;
    for (const ModuleEntry& m : registry.listModules()) {
        try {
            out.push_back(registry.load(m.category, m.name).info);
        } catch (const std::exception& e) {
            if (problems) problems->push_back(e.what());
        }
    }
    std::stable_sort(out.begin(), out.end(), [](const PluginInfo* a, const PluginInfo* b) {
        return a->category != b->category ? a->category < b->category : a->name < b->name;
    });
    return out;
}

}  // namespace pbrt
