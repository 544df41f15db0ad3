// The scene-file lexer: turns the text of one file into tokens that carry their file:line:col.
//
// It knows nothing about directives or parameters; it only recognises the lexical forms of the
// pbrt format:
//     identifier   [A-Za-z_][A-Za-z0-9_]*          (directive names, bare true/false, StartTime)
//     number       starts with a digit, '+', '-' or '.'; made of [0-9.eE+-]; parsed with
//                  std::from_chars (so "1.2.3", "1e", "-" and "0x12" are errors, while 1e999
//                  is +inf: finiteness is for the stage that uses the number)
//     string       "..." on one line, with the escapes \" \\ \n \t \r \'
//     [ and ]
//     # comment    to the end of the line (skipped)
// Tokens end at whitespace, brackets, quotes and '#'. A token longer than maxTokenLength
// (64 MiB by default) is an error, so malformed input cannot make one token eat all memory.
// Errors are SceneError at the exact location: an unterminated string at its opening quote.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "core/runtime/error.h"

namespace pbrt {

enum class TokenKind {
    Identifier,
    Number,
    String,
    LeftBracket,
    RightBracket,
    End,  // end of the file; location is just past the last character
};

// "identifier", "number", ... for messages.
const char* tokenKindName(TokenKind kind);

struct Token {
    TokenKind kind = TokenKind::End;
    // The token as written: for a string, the text between the quotes with escapes undecoded;
    // points into the SourceFile, which lives for the whole process.
    std::string_view text;
    double number = 0;  // Number: the value
    std::string value;  // String: the decoded value
    SourceLocation location;

    bool is(TokenKind k) const { return kind == k; }
    bool isIdentifier(std::string_view name) const {
        return kind == TokenKind::Identifier && text == name;
    }
    // A short description for messages: "number '12'", "string \"abc\"", "end of file".
    std::string describe() const;
};

class Lexer {
  public:
    static constexpr size_t kDefaultMaxTokenLength = size_t(64) << 20;  // 64 MiB

    explicit Lexer(const SourceFile* file, size_t maxTokenLength = kDefaultMaxTokenLength);

    // The next token; TokenKind::End (repeatedly) at the end. Throws SceneError on bad input.
    Token next();

    const SourceFile* file() const { return file_; }

  private:
    SourceLocation locationAt(size_t pos) const;
    [[noreturn]] void fail(size_t pos, const std::string& message) const;
    void skipSpaceAndComments();
    void checkLength(size_t start, size_t end) const;
    Token lexString(size_t start);
    Token lexNumber(size_t start);
    Token lexIdentifier(size_t start);

    const SourceFile* file_;
    std::string_view text_;
    size_t maxTokenLength_;
    size_t pos_ = 0;
    int line_ = 1;
    size_t lineStart_ = 0;  // offset of the first character of the current line
};

}  // namespace pbrt
