// Token positions: lines end at LF, CRLF or a lone CR; lines and columns are 64-bit, since a
// scene may be 4 GiB on one line.
#include <gtest/gtest.h>

#include <sys/mman.h>

#include <string>
#include <string_view>

#include "raytracer/tokenizer.h"

namespace rt {
namespace {

SourceLoc at(std::string_view text, size_t offset) { return positionOf(text, offset, "s.txt"); }

TEST(Tokenizer, LinesEndAtLfCrlfOrALoneCr) {
    EXPECT_EQ(at("ab\ncd", 4).line, 2);
    EXPECT_EQ(at("ab\ncd", 4).column, 2);
    EXPECT_EQ(at("ab\r\ncd", 5).line, 2);  // CRLF counts once
    EXPECT_EQ(at("ab\r\ncd", 5).column, 2);
    EXPECT_EQ(at("ab\rcd\rx", 6).line, 3);  // old Mac line ends
    EXPECT_EQ(at("ab\rcd\rx", 6).column, 1);
    EXPECT_EQ(at("\r\r\n\n\rx", 5).line, 5);  // CR, CRLF, LF, CR
    EXPECT_EQ(at("abc", 0).line, 1);
    EXPECT_EQ(at("abc", 0).column, 1);
    EXPECT_EQ(at("a\r", 2).line, 2);  // the end of a file after a lone CR
}

TEST(Tokenizer, ErrorAfterCrOnlyLinesNamesItsLine) {
    const std::string text = "Group {\rnumObjects 0\r}  Foo\r";
    Tokenizer tokens(text, "s.txt");
    while (tokens.peek().text != "Foo") tokens.next();
    const SourceLoc loc = tokens.locOf(tokens.peek());
    EXPECT_EQ(loc.line, 3);
    EXPECT_EQ(loc.column, 4);
}

// A token 2.2 GB into a one-line file: its column does not wrap around (it was -2094967295).
// The "file" is untouched anonymous memory, so no 2.2 GB is written.
TEST(Tokenizer, ColumnsBeyond2GiBAre64Bit) {
    constexpr size_t kOffset = 2200000000u;
    constexpr size_t kSize = kOffset + 4096;
    void* memory = ::mmap(nullptr, kSize, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (memory == MAP_FAILED) GTEST_SKIP() << "cannot map 2.2 GB of address space here";
    char* text = static_cast<char*>(memory);
    text[0] = '{';
    text[1] = '\n';
    text[kOffset] = 'x';
    const std::string_view view(text, kSize);
    Tokenizer tokens(view, "big.txt");
    Token token;
    token.kind = Token::Kind::Word;
    token.text = view.substr(kOffset, 1);
    const SourceLoc loc = tokens.locOf(token);
    EXPECT_EQ(loc.line, 2);
    EXPECT_EQ(loc.column, static_cast<int64_t>(kOffset - 2 + 1));
    ::munmap(memory, kSize);
}

}  // namespace
}  // namespace rt
