#include "raytracer/tokenizer.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace rt {

namespace {

// Character classes by table: the tokenizer looks at every byte of files of many megabytes.
enum : uint8_t { kOther = 0, kSpace = 1, kBrace = 2 };
constexpr std::array<uint8_t, 256> makeClasses() {
    std::array<uint8_t, 256> classes{};
    for (unsigned char c : {' ', '\t', '\r', '\n', '\f', '\v'}) classes[c] = kSpace;
    classes[static_cast<unsigned char>('{')] = kBrace;
    classes[static_cast<unsigned char>('}')] = kBrace;
    return classes;
}
constexpr std::array<uint8_t, 256> kClasses = makeClasses();

uint8_t classOf(char c) { return kClasses[static_cast<unsigned char>(c)]; }

}  // namespace

Tokenizer::Tokenizer(std::string_view text, std::string fileName)
    : m_text(text), m_fileName(std::move(fileName)) {
    advance();
}

Token Tokenizer::next() {
    Token t = m_current;
    if (t.kind != Token::Kind::End) advance();
    return t;
}

void Tokenizer::advance() {
    while (m_pos < m_text.size() && classOf(m_text[m_pos]) == kSpace) ++m_pos;
    m_current = Token{};
    m_current.text = m_text.substr(m_pos, 0);
    if (m_pos == m_text.size()) return;
    const size_t start = m_pos;
    const char c = m_text[m_pos];
    if (c == '{' || c == '}') {
        m_current.kind = c == '{' ? Token::Kind::OpenBrace : Token::Kind::CloseBrace;
        ++m_pos;
    } else {
        m_current.kind = Token::Kind::Word;
        while (m_pos < m_text.size() && classOf(m_text[m_pos]) == kOther) ++m_pos;
    }
    m_current.text = m_text.substr(start, m_pos - start);
}

SourceLoc Tokenizer::locOf(const Token& token) const {
    return positionOf(m_text, static_cast<size_t>(token.text.data() - m_text.data()), m_fileName);
}

SourceLoc positionOf(std::string_view text, size_t offset, const std::string& fileName) {
    // A line ends at LF, at CRLF (once), or at a lone CR (old Mac files). memchr finds each
    // candidate fast: this runs once, for an error, but may cross gigabytes.
    const char* begin = text.data();
    const char* end = begin + std::min(offset, text.size());
    const char* textEnd = begin + text.size();
    auto next = [&](const char* from, char c) {
        const void* found = from < end ? std::memchr(from, c, static_cast<size_t>(end - from)) : nullptr;
        return found ? static_cast<const char*>(found) : end;
    };
    int64_t line = 1;
    const char* lineStart = begin;
    const char* nextLf = next(begin, '\n');
    const char* nextCr = next(begin, '\r');
    while (true) {
        const bool isCr = nextCr < nextLf;
        const char* breakAt = isCr ? nextCr : nextLf;
        if (breakAt >= end) break;
        if (isCr) {
            nextCr = next(breakAt + 1, '\r');
            if (breakAt + 1 < textEnd && breakAt[1] == '\n') continue;  // CRLF: its LF counts
        } else {
            nextLf = next(breakAt + 1, '\n');
        }
        ++line;
        lineStart = breakAt + 1;
    }
    return {fileName, line, static_cast<int64_t>(end - lineStart) + 1};
}

std::string describe(const Token& token) {
    if (token.kind == Token::Kind::End) return "end of file";
    constexpr size_t kMaxShown = 40;
    std::string out = "'";
    for (size_t i = 0; i < token.text.size() && i < kMaxShown; ++i) {
        const unsigned char c = static_cast<unsigned char>(token.text[i]);
        if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') {
            out.push_back(static_cast<char>(c));
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        }
    }
    out += "'";
    if (token.text.size() > kMaxShown)
        out += " (" + std::to_string(token.text.size()) + " bytes, shown in part)";
    return out;
}

}  // namespace rt
