#include "bake/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/runtime/stats.h"  // jsonQuote

namespace pbrt::bake {

Json Json::number(double v) {
    Json j;
    j.type = Type::Number;
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    j.text.assign(buf, r.ptr);
    return j;
}

Json Json::number(int64_t v) {
    Json j;
    j.type = Type::Number;
    j.text = std::to_string(v);
    return j;
}

Json Json::string(const std::string& s) {
    Json j;
    j.type = Type::String;
    j.text = s;
    return j;
}

Json Json::array() {
    Json j;
    j.type = Type::Array;
    return j;
}

Json Json::object() {
    Json j;
    j.type = Type::Object;
    return j;
}

const Json* Json::find(const std::string& key) const {
    if (type != Type::Object) return nullptr;
    for (const auto& f : fields)
        if (f.first == key) return &f.second;
    return nullptr;
}

Json* Json::find(const std::string& key) {
    return const_cast<Json*>(static_cast<const Json*>(this)->find(key));
}

Json& Json::operator[](const std::string& key) {
    if (type != Type::Object) throw JsonError("not an object");
    if (Json* j = find(key)) return *j;
    fields.emplace_back(key, Json());
    return fields.back().second;
}

double Json::asDouble() const {
    if (type != Type::Number) throw JsonError("not a number");
    return std::strtod(text.c_str(), nullptr);
}

int64_t Json::asInteger() const {
    const double v = asDouble();
    if (std::floor(v) != v || std::abs(v) > 9007199254740992.0)
        throw JsonError("'" + text + "' is not a whole number");
    return static_cast<int64_t>(v);
}

namespace {

struct Parser {
    const std::string& s;
    size_t pos = 0;
    int depth = 0;

    [[noreturn]] void fail(const std::string& what) const {
        throw JsonError("byte " + std::to_string(pos) + ": " + what);
    }
    void space() {
        while (pos < s.size() &&
               (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\n' || s[pos] == '\r'))
            ++pos;
    }
    bool literal(const char* word) {
        const size_t n = std::char_traits<char>::length(word);
        if (s.compare(pos, n, word) != 0) return false;
        pos += n;
        return true;
    }
    static void appendUtf8(std::string& out, uint32_t c) {
        if (c < 0x80) {
            out += char(c);
        } else if (c < 0x800) {
            out += char(0xC0 | (c >> 6));
            out += char(0x80 | (c & 0x3F));
        } else if (c < 0x10000) {
            out += char(0xE0 | (c >> 12));
            out += char(0x80 | ((c >> 6) & 0x3F));
            out += char(0x80 | (c & 0x3F));
        } else {
            out += char(0xF0 | (c >> 18));
            out += char(0x80 | ((c >> 12) & 0x3F));
            out += char(0x80 | ((c >> 6) & 0x3F));
            out += char(0x80 | (c & 0x3F));
        }
    }
    uint32_t hex4() {
        if (pos + 4 > s.size()) fail("truncated \\u escape");
        uint32_t v = 0;
        for (int k = 0; k < 4; ++k) {
            const char c = s[pos++];
            v <<= 4;
            if (c >= '0' && c <= '9')
                v |= uint32_t(c - '0');
            else if (c >= 'a' && c <= 'f')
                v |= uint32_t(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F')
                v |= uint32_t(c - 'A' + 10);
            else
                fail("bad \\u escape");
        }
        return v;
    }
    std::string string() {
        ++pos;  // the opening quote
        std::string out;
        while (true) {
            if (pos >= s.size()) fail("unterminated string");
            const char c = s[pos++];
            if (c == '"') return out;
            if (static_cast<unsigned char>(c) < 0x20) fail("control character in a string");
            if (c != '\\') {
                out += c;
                continue;
            }
            if (pos >= s.size()) fail("unterminated string");
            const char e = s[pos++];
            switch (e) {
                case '"':
                    out += '"';
                    break;
                case '\\':
                    out += '\\';
                    break;
                case '/':
                    out += '/';
                    break;
                case 'b':
                    out += '\b';
                    break;
                case 'f':
                    out += '\f';
                    break;
                case 'n':
                    out += '\n';
                    break;
                case 'r':
                    out += '\r';
                    break;
                case 't':
                    out += '\t';
                    break;
                case 'u': {
                    uint32_t c1 = hex4();
                    if (c1 >= 0xD800 && c1 < 0xDC00 && s.compare(pos, 2, "\\u") == 0) {
                        pos += 2;
                        const uint32_t c2 = hex4();
                        if (c2 < 0xDC00 || c2 >= 0xE000) fail("bad surrogate pair");
                        c1 = 0x10000 + ((c1 - 0xD800) << 10) + (c2 - 0xDC00);
                    }
                    appendUtf8(out, c1);
                    break;
                }
                default:
                    fail(std::string("bad escape \\") + e);
            }
        }
    }
    Json value() {
        space();
        if (pos >= s.size()) fail("unexpected end of the document");
        if (++depth > 512) fail("nested too deeply");
        Json v;
        const char c = s[pos];
        if (c == '{') {
            v.type = Json::Type::Object;
            ++pos;
            space();
            if (pos < s.size() && s[pos] == '}') {
                ++pos;
            } else {
                while (true) {
                    space();
                    if (pos >= s.size() || s[pos] != '"') fail("expected a key");
                    std::string key = string();
                    space();
                    if (pos >= s.size() || s[pos] != ':') fail("expected ':'");
                    ++pos;
                    v.fields.emplace_back(std::move(key), value());
                    space();
                    if (pos < s.size() && s[pos] == ',') {
                        ++pos;
                        continue;
                    }
                    if (pos < s.size() && s[pos] == '}') {
                        ++pos;
                        break;
                    }
                    fail("expected ',' or '}'");
                }
            }
        } else if (c == '[') {
            v.type = Json::Type::Array;
            ++pos;
            space();
            if (pos < s.size() && s[pos] == ']') {
                ++pos;
            } else {
                while (true) {
                    v.items.push_back(value());
                    space();
                    if (pos < s.size() && s[pos] == ',') {
                        ++pos;
                        continue;
                    }
                    if (pos < s.size() && s[pos] == ']') {
                        ++pos;
                        break;
                    }
                    fail("expected ',' or ']'");
                }
            }
        } else if (c == '"') {
            v.type = Json::Type::String;
            v.text = string();
        } else if (literal("true")) {
            v.type = Json::Type::Bool;
            v.text = "true";
        } else if (literal("false")) {
            v.type = Json::Type::Bool;
            v.text = "false";
        } else if (literal("null")) {
            v.type = Json::Type::Null;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            const size_t start = pos;
            if (s[pos] == '-') ++pos;
            while (pos < s.size() &&
                   ((s[pos] >= '0' && s[pos] <= '9') || s[pos] == '.' || s[pos] == 'e' ||
                    s[pos] == 'E' || s[pos] == '+' || s[pos] == '-'))
                ++pos;
            v.type = Json::Type::Number;
            v.text = s.substr(start, pos - start);
            char* end = nullptr;
            std::strtod(v.text.c_str(), &end);
            if (end != v.text.c_str() + v.text.size()) fail("bad number '" + v.text + "'");
        } else {
            fail(std::string("unexpected character '") + c + "'");
        }
        --depth;
        return v;
    }
};

void write(const Json& v, std::string& out) {
    switch (v.type) {
        case Json::Type::Null:
            out += "null";
            break;
        case Json::Type::Bool:
        case Json::Type::Number:
            out += v.text;
            break;
        case Json::Type::String:
            out += jsonQuote(v.text);
            break;
        case Json::Type::Array:
            out += '[';
            for (size_t k = 0; k < v.items.size(); ++k) {
                if (k) out += ',';
                write(v.items[k], out);
            }
            out += ']';
            break;
        case Json::Type::Object:
            out += '{';
            for (size_t k = 0; k < v.fields.size(); ++k) {
                if (k) out += ',';
                out += jsonQuote(v.fields[k].first);
                out += ':';
                write(v.fields[k].second, out);
            }
            out += '}';
            break;
    }
}

}  // namespace

Json parseJson(const std::string& text) {
    Parser p{text};
    Json v = p.value();
    p.space();
    if (p.pos != text.size()) p.fail("unexpected text after the document");
    return v;
}

std::string writeJson(const Json& value) {
    std::string out;
    write(value, out);
    return out;
}

}  // namespace pbrt::bake
