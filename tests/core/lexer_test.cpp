#include "core/scene/lexer.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/runtime/error.h"
#include "core/scene/parser.h"

namespace pbrt {
namespace {

std::vector<Token> lexAll(const std::string& text, const std::string& name = "lex.pbrt",
                          size_t maxToken = Lexer::kDefaultMaxTokenLength) {
    const SourceFile* file = SourceRegistry::instance().add(name, text);
    Lexer lexer(file, maxToken);
    std::vector<Token> tokens;
    for (;;) {
        Token t = lexer.next();
        tokens.push_back(t);
        if (t.kind == TokenKind::End) break;
    }
    return tokens;
}

// Lexes text expecting a SceneError; returns it.
SceneError lexError(const std::string& text, size_t maxToken = Lexer::kDefaultMaxTokenLength) {
    try {
        lexAll(text, "bad.pbrt", maxToken);
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "no SceneError for: " << text.substr(0, 80);
    return SceneError(SourceLocation(), "none");
}

// Splits a formatted message into its lines.
std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    for (;;) {
        size_t nl = s.find('\n', start);
        out.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
        if (nl == std::string::npos) break;
        start = nl + 1;
    }
    return out;
}

// Checks "bad.pbrt:line:col: error: ..." + source line + caret under col.
void expectErrorAt(const SceneError& e, int line, int column, const std::string& sourceLine,
                   const std::string& messagePart) {
    std::string prefix =
        "bad.pbrt:" + std::to_string(line) + ":" + std::to_string(column) + ": error: ";
    std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_NE(e.message().find(messagePart), std::string::npos) << e.message();
    std::vector<std::string> l = lines(what);
    ASSERT_EQ(l.size(), 3u) << what;
    EXPECT_EQ(l[1], "    " + sourceLine);
    EXPECT_EQ(l[2], "    " + std::string(static_cast<size_t>(column - 1), ' ') + "^");
    EXPECT_EQ(e.location().line, line);
    EXPECT_EQ(e.location().column, column);
}

TEST(LexerTest, TokenKindsTextAndLocations) {
    auto t = lexAll("Shape \"sphere\"\n  \"float radius\" [ 2.5 ]\n");
    ASSERT_EQ(t.size(), 7u);
    EXPECT_EQ(t[0].kind, TokenKind::Identifier);
    EXPECT_EQ(t[0].text, "Shape");
    EXPECT_EQ(t[0].location.line, 1);
    EXPECT_EQ(t[0].location.column, 1);
    EXPECT_EQ(t[1].kind, TokenKind::String);
    EXPECT_EQ(t[1].value, "sphere");
    EXPECT_EQ(t[1].location.column, 7);
    EXPECT_EQ(t[2].kind, TokenKind::String);
    EXPECT_EQ(t[2].value, "float radius");
    EXPECT_EQ(t[2].location.line, 2);
    EXPECT_EQ(t[2].location.column, 3);
    EXPECT_EQ(t[3].kind, TokenKind::LeftBracket);
    EXPECT_EQ(t[3].location.column, 18);
    EXPECT_EQ(t[4].kind, TokenKind::Number);
    EXPECT_DOUBLE_EQ(t[4].number, 2.5);
    EXPECT_EQ(t[4].text, "2.5");
    EXPECT_EQ(t[4].location.column, 20);
    EXPECT_EQ(t[5].kind, TokenKind::RightBracket);
    EXPECT_EQ(t[5].location.column, 24);
    EXPECT_EQ(t[6].kind, TokenKind::End);
    EXPECT_EQ(t[6].location.line, 3);
    EXPECT_EQ(t[0].location.path(), "lex.pbrt");
    EXPECT_EQ(t[0].location.sourceLine(), "Shape \"sphere\"");
}

TEST(LexerTest, BracketsNeedNoSpaces) {
    auto t = lexAll("[1 2][\"a\"]x");
    ASSERT_EQ(t.size(), 9u);
    EXPECT_EQ(t[0].kind, TokenKind::LeftBracket);
    EXPECT_EQ(t[1].number, 1);
    EXPECT_EQ(t[2].number, 2);
    EXPECT_EQ(t[3].kind, TokenKind::RightBracket);
    EXPECT_EQ(t[4].kind, TokenKind::LeftBracket);
    EXPECT_EQ(t[5].value, "a");
    EXPECT_EQ(t[6].kind, TokenKind::RightBracket);
    EXPECT_EQ(t[7].kind, TokenKind::Identifier);
    EXPECT_EQ(t[7].location.column, 11);
}

TEST(LexerTest, CommentsAreSkipped) {
    auto t = lexAll("# a comment \"unterminated\n  WorldBegin # trailing [ 1\n\"#not\" #x");
    ASSERT_EQ(t.size(), 3u);
    EXPECT_TRUE(t[0].isIdentifier("WorldBegin"));
    EXPECT_EQ(t[0].location.line, 2);
    EXPECT_EQ(t[0].location.column, 3);
    EXPECT_EQ(t[1].kind, TokenKind::String);
    EXPECT_EQ(t[1].value, "#not");
    EXPECT_EQ(t[1].location.line, 3);
    EXPECT_EQ(t[2].kind, TokenKind::End);
}

TEST(LexerTest, StringEscapes) {
    auto t = lexAll(R"("a\"b" "back\\slash" "x\ny\tz" "plain" "")");
    ASSERT_EQ(t.size(), 6u);
    EXPECT_EQ(t[0].value, "a\"b");
    EXPECT_EQ(t[0].text, "a\\\"b");  // as written
    EXPECT_EQ(t[1].value, "back\\slash");
    EXPECT_EQ(t[2].value, "x\ny\tz");
    EXPECT_EQ(t[3].value, "plain");
    EXPECT_EQ(t[4].value, "");
    EXPECT_EQ(t[4].kind, TokenKind::String);
}

TEST(LexerTest, Numbers) {
    auto t = lexAll("0 -3 +4 2.5 .5 5. -.25e-1 1E3 6e+2 123456789012");
    std::vector<double> expected = {0, -3, 4, 2.5, 0.5, 5, -0.025, 1000, 600, 123456789012.0};
    ASSERT_EQ(t.size(), expected.size() + 1);
    for (size_t i = 0; i < expected.size(); ++i) {
        EXPECT_EQ(t[i].kind, TokenKind::Number) << i;
        EXPECT_DOUBLE_EQ(t[i].number, expected[i]) << i;
    }
}

TEST(LexerTest, HugeNumbersLexAsInfinity) {
    auto t = lexAll("1e999 -1e999 1e-999");
    ASSERT_EQ(t.size(), 4u);
    EXPECT_TRUE(std::isinf(t[0].number));
    EXPECT_GT(t[0].number, 0);
    EXPECT_TRUE(std::isinf(t[1].number));
    EXPECT_LT(t[1].number, 0);
    EXPECT_EQ(t[2].number, 0.0);
}

TEST(LexerTest, BadNumbers) {
    for (const char* bad :
         {"1.2.3", "1e", "-", "0x12", "+-1", "12abc", ".", "1e5.5", "--2", "+", "1,5"}) {
        std::string text = std::string("Translate ") + bad + " 0 0";
        SceneError e = lexError(text);
        expectErrorAt(e, 1, 11, text, "bad number");
    }
}

TEST(LexerTest, BadNumberOnLaterLine) {
    SceneError e = lexError("Translate 1 2 3\n  Scale 1.2.3 1 1\n");
    expectErrorAt(e, 2, 9, "  Scale 1.2.3 1 1", "bad number '1.2.3'");
}

TEST(LexerTest, UnterminatedStringPointsAtOpeningQuote) {
    SceneError e = lexError("Shape \"sphere\"\n  Material \"matte");
    expectErrorAt(e, 2, 12, "  Material \"matte", "unterminated string");
    // A string may not run over a newline.
    SceneError e2 = lexError("Film \"image\n\"");
    expectErrorAt(e2, 1, 6, "Film \"image", "unterminated string");
    // Nor may an escape at the very end hide the end of the file.
    SceneError e3 = lexError("Film \"image\\");
    expectErrorAt(e3, 1, 6, "Film \"image\\", "unterminated string");
}

TEST(LexerTest, UnknownEscape) {
    SceneError e = lexError("Film \"a\\qb\"");
    expectErrorAt(e, 1, 8, "Film \"a\\qb\"", "unknown escape sequence '\\q'");
}

TEST(LexerTest, UnexpectedCharacters) {
    SceneError e = lexError("WorldBegin\n@");
    expectErrorAt(e, 2, 1, "@", "unexpected character '@'");
    SceneError e2 = lexError("Shape-x");
    expectErrorAt(e2, 1, 6, "Shape-x", "unexpected character '-'");
    SceneError e3 = lexError("{");
    expectErrorAt(e3, 1, 1, "{", "unexpected character");
}

TEST(LexerTest, CarriageReturnsAndTabs) {
    auto t = lexAll("WorldBegin\r\n\tShape \"x\"\r\n");
    ASSERT_EQ(t.size(), 4u);
    EXPECT_EQ(t[1].location.line, 2);
    EXPECT_EQ(t[1].location.column, 2);
    EXPECT_EQ(t[1].location.sourceLine(), "\tShape \"x\"");
    EXPECT_EQ(t[2].location.column, 8);
}

TEST(LexerTest, ByteOrderMarkIsSkipped) {
    auto t = lexAll("\xEF\xBB\xBFWorldBegin");
    ASSERT_EQ(t.size(), 2u);
    EXPECT_TRUE(t[0].isIdentifier("WorldBegin"));
}

TEST(LexerTest, EndRepeats) {
    const SourceFile* file = SourceRegistry::instance().add("end.pbrt", "  ");
    Lexer lexer(file);
    EXPECT_EQ(lexer.next().kind, TokenKind::End);
    EXPECT_EQ(lexer.next().kind, TokenKind::End);
}

TEST(LexerTest, TokenLengthLimit) {
    // With a small limit, each kind of token is cut off at the limit.
    SceneError e = lexError("Film \"" + std::string(100, 'a') + "\"", 64);
    EXPECT_EQ(e.location().column, 6);
    EXPECT_NE(e.message().find("token longer than 64 bytes"), std::string::npos);
    SceneError e2 = lexError("x" + std::string(100, 'b'), 64);
    EXPECT_NE(e2.message().find("token longer than"), std::string::npos);
    SceneError e3 = lexError("1" + std::string(100, '0'), 64);
    EXPECT_NE(e3.message().find("token longer than"), std::string::npos);
    // At the limit is fine.
    auto t = lexAll("\"" + std::string(62, 'a') + "\"", "ok.pbrt", 64);
    EXPECT_EQ(t[0].value.size(), 62u);
}

TEST(LexerTest, DefaultTokenLimitIs64MiB) {
    std::string big = "Film \"" + std::string((size_t(64) << 20) + 1, 'a') + "\"";
    SceneError e = lexError(big);
    EXPECT_EQ(e.location().column, 6);
    EXPECT_NE(e.message().find("token longer than"), std::string::npos);
    // The message shows a bounded excerpt of the huge line, not all of it.
    EXPECT_LT(std::string(e.what()).size(), 1000u);
}

TEST(LexerTest, UnterminatedArrayPointsAtBracket) {
    // Arrays are the parser's business, but the error is a lexical one to the user.
    Diagnostics diag;
    diag.setQuiet(true);
    try {
        parseSceneString("WorldBegin\nShape \"sphere\" \"float radius\" [ 1\n", "bad.pbrt", diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        expectErrorAt(e, 2, 31, "Shape \"sphere\" \"float radius\" [ 1", "unterminated array");
    }
    try {
        parseSceneString("Shape \"sphere\" \"float radius\" [ 1\nWorldEnd\n", "bad.pbrt", diag);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        expectErrorAt(e, 1, 31, "Shape \"sphere\" \"float radius\" [ 1", "unterminated array");
        EXPECT_NE(e.message().find("'WorldEnd'"), std::string::npos) << e.message();
    }
}

TEST(LexerTest, DescribeTokens) {
    auto t = lexAll("Foo 12 \"s\" [");
    EXPECT_EQ(t[0].describe(), "'Foo'");
    EXPECT_EQ(t[1].describe(), "number 12");
    EXPECT_EQ(t[2].describe(), "string \"s\"");
    EXPECT_EQ(t[3].describe(), "'['");
    EXPECT_EQ(t[4].describe(), "end of file");
}

}  // namespace
}  // namespace pbrt
