#include "core/runtime/error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace pbrt {

SourceRegistry& SourceRegistry::instance() {
    static SourceRegistry registry;
    return registry;
}

const SourceFile* SourceRegistry::add(std::string path, std::string text) {
    auto file = std::make_unique<SourceFile>();
    file->path = std::move(path);
    file->text = std::move(text);
    std::lock_guard<std::mutex> lock(mutex_);
    files_.push_back(std::move(file));
    return files_.back().get();
}

std::string SourceLocation::str() const {
    if (!file) return std::string();
    std::string s = file->path;
    if (line > 0) {
        s += ":" + std::to_string(line);
        if (column > 0) s += ":" + std::to_string(column);
    }
    return s;
}

std::string_view SourceLocation::sourceLine() const {
    if (!file || line <= 0) return {};
    std::string_view text = file->text;
    size_t pos = 0;
    for (int l = 1; l < line; ++l) {
        pos = text.find('\n', pos);
        if (pos == std::string_view::npos) return {};
        ++pos;
    }
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view result = text.substr(pos, end - pos);
    if (!result.empty() && result.back() == '\r') result.remove_suffix(1);
    return result;
}

std::string formatDiagnostic(Severity severity, const SourceLocation& loc,
                             std::string_view message) {
    std::string out;
    std::string where = loc.str();
    // Without a location, the program's name says where the message comes from.
    out += where.empty() ? diagnosticProgramName() + ": " : where + ": ";
    out += severity == Severity::Error ? "error: " : "warning: ";
    out += message;
    std::string_view line = loc.sourceLine();
    // Very long lines (a 100 MB token) are cut around the caret so the message stays readable.
    constexpr size_t kMaxShown = 160;
    if (!line.empty() && loc.column > 0) {
        size_t caret = static_cast<size_t>(loc.column - 1);
        size_t start = 0;
        if (caret > kMaxShown / 2 && line.size() > kMaxShown) start = caret - kMaxShown / 2;
        std::string_view shown = line.substr(start, kMaxShown);
        out += "\n    ";
        out += shown;
        out += "\n    ";
        for (size_t i = start; i < caret && i < line.size(); ++i)
            out += (line[i] == '\t') ? '\t' : ' ';
        out += '^';
    }
    return out;
}

SceneError::SceneError(const SourceLocation& loc, const std::string& message)
    : std::runtime_error(formatDiagnostic(Severity::Error, loc, message)),
      location_(loc),
      message_(message) {}

SceneError::SceneError(const SourceLocation& loc, const std::string& message,
                       const std::string& formatted)
    : std::runtime_error(formatted), location_(loc), message_(message) {}

void throwSceneError(const SourceLocation& loc, const std::string& message) {
    throw SceneError(loc, message);
}

namespace {
std::string& programName() {
    static std::string name = "pbrt";
    return name;
}
}  // namespace

void setDiagnosticProgramName(const std::string& name) {
    programName() = name;
}

const std::string& diagnosticProgramName() {
    return programName();
}

std::string withoutPath(std::string message, const std::string& path) {
    if (path.empty()) return message;
    for (const std::string& form : {"\"" + path + "\"", "'" + path + "'", path}) {
        for (size_t at = message.find(form); at != std::string::npos; at = message.find(form))
            message.erase(at, form.size());
    }
    // Tidy what the cut leaves: "file . x" -> "file. x" (not "Invalid .ply" -> "Invalid.ply"),
    // doubled spaces.
    for (size_t at = 0; at + 1 < message.size();) {
        const char next = message[at + 1];
        const bool punctuation = next == '.' || next == ',' || next == ':';
        const bool endsThere = at + 2 >= message.size() || message[at + 2] == ' ';
        if (message[at] == ' ' && ((punctuation && endsThere) || next == ' ')) {
            message.erase(at, 1);
        } else {
            ++at;
        }
    }
    while (!message.empty() && message.back() == ' ') message.pop_back();
    return message;
}

void requireReadableFile(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
    std::fclose(f);
}

Diagnostics::Diagnostics()
    : sink_([](const std::string& formatted) { std::cerr << formatted << "\n"; }) {}

Diagnostics::Diagnostics(Sink sink) : sink_(std::move(sink)) {}

void Diagnostics::warning(const SourceLocation& loc, const std::string& message) {
    std::string formatted = formatDiagnostic(Severity::Warning, loc, message);
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(message);
    formatted_.push_back(formatted);
    if (!quiet_ && sink_) sink_(formatted);
}

void Diagnostics::warningOnce(const std::string& key, const SourceLocation& loc,
                              const std::string& message) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!onceKeys_.insert(key).second) return;
    }
    warning(loc, message);
}

size_t Diagnostics::warningCount() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_.size();
}

std::vector<std::string> Diagnostics::warnings() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
}

std::vector<std::string> Diagnostics::formattedWarnings() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return formatted_;
}

}  // namespace pbrt
