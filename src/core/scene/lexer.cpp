#include "core/scene/lexer.h"

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace pbrt {

namespace {

inline bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Characters that end a bare token (number or identifier).
inline bool isDelimiter(char c) {
    return isSpace(c) || c == '[' || c == ']' || c == '"' || c == '#';
}

inline bool isDigit(char c) {
    return c >= '0' && c <= '9';
}
inline bool isAlpha(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
inline bool isIdentStart(char c) {
    return isAlpha(c) || c == '_';
}
inline bool isIdentChar(char c) {
    return isAlpha(c) || isDigit(c) || c == '_';
}
inline bool isNumberStart(char c) {
    return isDigit(c) || c == '+' || c == '-' || c == '.';
}
inline bool isNumberChar(char c) {
    return isDigit(c) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

// A character as it should appear in a message.
std::string printable(char c) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) return std::string(1, c);
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", u);
    return buf;
}

// The start of a token as it should appear in a message: control characters escaped (a NUL
// would end the message where it is printed, a carriage return would overwrite it).
std::string shortened(std::string_view s) {
    constexpr size_t kMax = 40;
    std::string out;
    for (size_t i = 0; i < s.size() && i < kMax; ++i) {
        const unsigned char u = static_cast<unsigned char>(s[i]);
        out += u < 0x20 || u == 0x7f ? printable(s[i]) : std::string(1, s[i]);
    }
    if (s.size() > kMax) out += "...";
    return out;
}

}  // namespace

const char* tokenKindName(TokenKind kind) {
    switch (kind) {
        case TokenKind::Identifier:
            return "identifier";
        case TokenKind::Number:
            return "number";
        case TokenKind::String:
            return "string";
        case TokenKind::LeftBracket:
            return "'['";
        case TokenKind::RightBracket:
            return "']'";
        case TokenKind::End:
            return "end of file";
    }
    return "?";
}

std::string Token::describe() const {
    switch (kind) {
        case TokenKind::Identifier:
            return "'" + shortened(text) + "'";
        case TokenKind::Number:
            return "number " + shortened(text);
        case TokenKind::String:
            return "string \"" + shortened(text) + "\"";
        default:
            return tokenKindName(kind);
    }
}

Lexer::Lexer(const SourceFile* file, size_t maxTokenLength)
    : file_(file), text_(file->text), maxTokenLength_(maxTokenLength) {
    // A UTF-8 byte order mark is not part of the scene.
    if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) {
        pos_ = 3;
        lineStart_ = 3;
    }
}

SourceLocation Lexer::locationAt(size_t pos) const {
    SourceLocation loc;
    loc.file = file_;
    loc.line = line_;
    loc.column = static_cast<int>(pos - lineStart_) + 1;
    return loc;
}

void Lexer::fail(size_t pos, const std::string& message) const {
    throwSceneError(locationAt(pos), message);
}

void Lexer::skipSpaceAndComments() {
    const size_t n = text_.size();
    while (pos_ < n) {
        char c = text_[pos_];
        if (c == '\n') {
            ++pos_;
            ++line_;
            lineStart_ = pos_;
        } else if (isSpace(c)) {
            ++pos_;
        } else if (c == '#') {
            size_t eol = text_.find('\n', pos_);
            pos_ = eol == std::string_view::npos ? n : eol;
        } else {
            break;
        }
    }
}

void Lexer::checkLength(size_t start, size_t end) const {
    if (end - start > maxTokenLength_)
        fail(start, "token longer than " + std::to_string(maxTokenLength_) + " bytes");
}

Token Lexer::next() {
    skipSpaceAndComments();
    Token tok;
    tok.location = locationAt(pos_);
    if (pos_ >= text_.size()) {
        tok.kind = TokenKind::End;
        return tok;
    }
    const size_t start = pos_;
    const char c = text_[pos_];
    if (c == '[' || c == ']') {
        tok.kind = c == '[' ? TokenKind::LeftBracket : TokenKind::RightBracket;
        tok.text = text_.substr(pos_, 1);
        ++pos_;
        return tok;
    }
    if (c == '"') return lexString(start);
    if (isNumberStart(c)) return lexNumber(start);
    if (isIdentStart(c)) return lexIdentifier(start);
    fail(start, "unexpected character '" + printable(c) + "'");
}

Token Lexer::lexString(size_t start) {
    Token tok;
    tok.kind = TokenKind::String;
    tok.location = locationAt(start);
    const size_t n = text_.size();
    // Never look further than the longest allowed token (the quotes count).
    const size_t limit = maxTokenLength_ < n - start ? start + maxTokenLength_ : n;
    size_t p = start + 1;
    size_t chunkStart = p;  // start of the run of plain characters not yet copied to value
    bool escaped = false;
    for (;;) {
        if (p >= limit) {
            if (limit < n)
                fail(start, "token longer than " + std::to_string(maxTokenLength_) + " bytes");
            fail(start, "unterminated string");
        }
        char ch = text_[p];
        if (ch == '"') break;
        if (ch == '\n') fail(start, "unterminated string (strings end on the line they begin)");
        if (ch == '\\') {
            if (p + 1 >= limit || text_[p + 1] == '\n') fail(start, "unterminated string");
            tok.value.append(text_.data() + chunkStart, p - chunkStart);
            char e = text_[p + 1];
            switch (e) {
                case '"':
                    tok.value += '"';
                    break;
                case '\\':
                    tok.value += '\\';
                    break;
                case '\'':
                    tok.value += '\'';
                    break;
                case 'n':
                    tok.value += '\n';
                    break;
                case 't':
                    tok.value += '\t';
                    break;
                case 'r':
                    tok.value += '\r';
                    break;
                default:
                    fail(p, "unknown escape sequence '\\" + printable(e) + "' in string");
            }
            escaped = true;
            p += 2;
            chunkStart = p;
            continue;
        }
        ++p;
    }
    tok.text = text_.substr(start + 1, p - start - 1);
    if (escaped)
        tok.value.append(text_.data() + chunkStart, p - chunkStart);
    else
        tok.value.assign(tok.text.data(), tok.text.size());
    pos_ = p + 1;
    checkLength(start, pos_);
    return tok;
}

Token Lexer::lexNumber(size_t start) {
    const size_t n = text_.size();
    size_t p = start;
    bool onlyNumberChars = true;
    while (p < n && !isDelimiter(text_[p])) {
        onlyNumberChars = onlyNumberChars && isNumberChar(text_[p]);
        ++p;
        if (p - start > maxTokenLength_) checkLength(start, p);
    }
    Token tok;
    tok.kind = TokenKind::Number;
    tok.location = locationAt(start);
    tok.text = text_.substr(start, p - start);
    pos_ = p;

    std::string_view s = tok.text;
    auto bad = [&]() { fail(start, "bad number '" + shortened(tok.text) + "'"); };
    if (!onlyNumberChars) bad();
    // from_chars takes no leading '+'.
    if (s[0] == '+') {
        s.remove_prefix(1);
        if (s.empty() || s[0] == '+' || s[0] == '-') bad();
    }
    const char* first = s.data();
    const char* last = s.data() + s.size();
    double value = 0;
    auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
    if (ptr != last) bad();
    if (ec == std::errc::result_out_of_range) {
        // from_chars leaves the value untouched on overflow/underflow; strtod gives +-inf or
        // the nearest subnormal/zero, which is what a number like 1e999 should mean here.
        std::string copy(s);
        value = std::strtod(copy.c_str(), nullptr);
    } else if (ec != std::errc()) {
        bad();
    }
    tok.number = value;
    return tok;
}

Token Lexer::lexIdentifier(size_t start) {
    const size_t n = text_.size();
    size_t p = start;
    while (p < n && !isDelimiter(text_[p])) {
        if (!isIdentChar(text_[p]))
            fail(p, "unexpected character '" + printable(text_[p]) + "' in '" +
                        shortened(text_.substr(start, p + 1 - start)) + "'");
        ++p;
        if (p - start > maxTokenLength_) checkLength(start, p);
    }
    Token tok;
    tok.kind = TokenKind::Identifier;
    tok.location = locationAt(start);
    tok.text = text_.substr(start, p - start);
    pos_ = p;
    return tok;
}

}  // namespace pbrt
