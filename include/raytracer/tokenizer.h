#pragma once

#include <string>
#include <string_view>

#include "raytracer/diagnostics.h"

namespace rt {

// A word, a number or a brace of a scene file, viewing the file's text.
struct Token {
    enum class Kind { Word, OpenBrace, CloseBrace, End };
    Kind kind = Kind::End;
    std::string_view text;  // for End: empty, at the end of the file
};

// Splits scene text into tokens: runs of non-space characters, with '{' and '}' tokens of
// their own. Any ASCII space, tab, CR or LF separates, so CRLF files and tabs read the same.
// Lines and columns count from 1; a column counts bytes; LF, CRLF and a lone CR end a line.
// They are worked out only when asked for (for an error message), as ninja's lexer does: the
// hot loop only looks for spaces.
class Tokenizer {
public:
    Tokenizer(std::string_view text, std::string fileName);

    const Token& peek() const { return m_current; }
    Token next();

    const std::string& fileName() const { return m_fileName; }
    SourceLoc locOf(const Token& token) const;

    // The whole text, and where a token of it starts: for a reader that reads a stretch of it
    // without tokens (plain_sphere_block.h) and then lets the tokenizer go on after it.
    std::string_view text() const { return m_text; }
    size_t offsetOf(const Token& token) const { return static_cast<size_t>(token.text.data() - m_text.data()); }
    // The next token is the first at or after offset (<= the text's size).
    void resumeAt(size_t offset) {
        m_pos = offset;
        advance();
    }

private:
    void advance();

    std::string_view m_text;
    std::string m_fileName;
    size_t m_pos = 0;
    Token m_current;
};

// The line and column of the byte at offset in text: lines end at LF, CRLF or a lone CR.
SourceLoc positionOf(std::string_view text, size_t offset, const std::string& fileName);

// How a token is shown in a message: quoted, with unprintable bytes escaped and very long
// tokens cut short, so binary garbage still gives a readable one-line error.
std::string describe(const Token& token);

}  // namespace rt
