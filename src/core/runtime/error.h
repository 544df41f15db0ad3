// Source locations, scene errors and the diagnostics sink shared by every stage.
//
// Every message the user sees about a scene reads
//     file:line:col: error: message
//         <the source line>
//         ^
// so that editors and humans find the spot; a message without a location reads
//     pbrt: warning: message
// Errors are exceptions (SceneError) carrying the
// location; warnings go through Diagnostics, which also de-duplicates "once" warnings.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pbrt {

// A file whose text has been read. Owned by SourceRegistry for the life of the process, so a
// SourceLocation can point at it cheaply and still show the source line in a message.
struct SourceFile {
    std::string path;  // as given (resolved against the including file)
    std::string text;
};

// Interns SourceFile objects; never frees them (locations may outlive the parse).
class SourceRegistry {
  public:
    static SourceRegistry& instance();
    // Registers text under path and returns the stable SourceFile.
    const SourceFile* add(std::string path, std::string text);

  private:
    std::mutex mutex_;
    std::vector<std::unique_ptr<SourceFile>> files_;
};

struct SourceLocation {
    const SourceFile* file = nullptr;  // nullptr: not from a file (command line, defaults)
    int line = 0;                      // 1-based; 0 = unknown
    int column = 0;                    // 1-based; 0 = unknown

    bool valid() const { return file != nullptr && line > 0; }
    std::string path() const { return file ? file->path : std::string(); }
    // "file:line:col", or "" when invalid.
    std::string str() const;
    // The text of the source line, without its newline ("" when unknown).
    std::string_view sourceLine() const;
};

enum class Severity { Warning, Error };

// The name a message without a location starts with ("pbrt" unless a tool sets its own, as
// pbrt-vismap does in main).
void setDiagnosticProgramName(const std::string& name);
const std::string& diagnosticProgramName();

// Formats one message in the canonical form, with source line and caret when known.
std::string formatDiagnostic(Severity severity, const SourceLocation& loc,
                             std::string_view message);

// A scene error: bad input that stops loading. what() is the fully formatted message.
class SceneError : public std::runtime_error {
  public:
    SceneError(const SourceLocation& loc, const std::string& message);
    // With the text already formatted (several errors reported at once).
    SceneError(const SourceLocation& loc, const std::string& message, const std::string& formatted);
    const SourceLocation& location() const { return location_; }
    const std::string& message() const { return message_; }

  private:
    SourceLocation location_;
    std::string message_;
};

// A usage error (bad command line): exit status 2.
class UsageError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Throws SceneError; the one way code reports bad input.
[[noreturn]] void throwSceneError(const SourceLocation& loc, const std::string& message);

// A library's error message (OpenEXR, assimp, libpng) for a message that names `path` itself:
// the path taken out of it ("Cannot read image file "a.exr". Bad magic" -> "Cannot read image
// file. Bad magic"), so that a message names each path once.
std::string withoutPath(std::string libraryMessage, const std::string& path);
// Throws "cannot read 'PATH': REASON" (strerror) unless the file can be opened for reading, so
// that a missing file gets the system's reason and not each library's wording of it.
void requireReadableFile(const std::string& path);

// Collects warnings. Thread-safe. By default prints each to stderr as it arrives.
class Diagnostics {
  public:
    using Sink = std::function<void(const std::string& formatted)>;

    Diagnostics();
    explicit Diagnostics(Sink sink);

    void warning(const SourceLocation& loc, const std::string& message);
    // Warns only the first time `key` is seen (e.g. "material:plastic").
    void warningOnce(const std::string& key, const SourceLocation& loc, const std::string& message);

    void setQuiet(bool quiet) { quiet_ = quiet; }
    size_t warningCount() const;
    // Raw messages (without location), in order, for tests.
    std::vector<std::string> warnings() const;
    // Formatted messages, in order, for tests.
    std::vector<std::string> formattedWarnings() const;

  private:
    mutable std::mutex mutex_;
    Sink sink_;
    bool quiet_ = false;
    std::set<std::string> onceKeys_;
    std::vector<std::string> messages_;
    std::vector<std::string> formatted_;
};

}  // namespace pbrt
