#include "json_locations.h"

#include <cctype>

#include "snell/core/error.h"

namespace snell {

namespace {

class Scanner {
  public:
    Scanner(std::string_view text, JsonLocations& out) : text_(text), out_(out) {}

    void value(const std::string& path) {
        skipSpace();
        out_.emplace(path, TextPosition{line_, column_});
        if (atEnd()) return;
        const char c = text_[pos_];
        if (c == '{') {
            advance();
            skipSpace();
            if (peek() == '}') return advance();
            while (!atEnd()) {
                skipSpace();
                const TextPosition keyPosition{line_, column_};
                const std::string key = string();
                out_.emplace(keyLocationPath(path.empty() ? key : path + "." + key), keyPosition);
                skipSpace();
                advance();  // ':'
                value(path.empty() ? key : path + "." + key);
                skipSpace();
                if (peek() == ',') {
                    advance();
                    continue;
                }
                advance();  // '}'
                return;
            }
        } else if (c == '[') {
            advance();
            skipSpace();
            if (peek() == ']') return advance();
            for (int index = 0; !atEnd(); ++index) {
                value(path + "[" + std::to_string(index) + "]");
                skipSpace();
                if (peek() == ',') {
                    advance();
                    continue;
                }
                advance();  // ']'
                return;
            }
        } else if (c == '"') {
            string();
        } else {
            while (!atEnd() && (std::isalnum(static_cast<unsigned char>(peek())) || peek() == '-' ||
                                peek() == '+' || peek() == '.'))
                advance();
        }
    }

  private:
    bool atEnd() const { return pos_ >= text_.size(); }
    char peek() const { return atEnd() ? '\0' : text_[pos_]; }
    void advance() {
        if (atEnd()) return;
        if (text_[pos_] == '\n') {
            ++line_;
            column_ = 1;
        } else if ((static_cast<unsigned char>(text_[pos_]) & 0xC0) != 0x80) {
            ++column_;  // count UTF-8 code points, not continuation bytes
        }
        ++pos_;
    }
    void skipSpace() {
        while (!atEnd() && std::isspace(static_cast<unsigned char>(peek()))) advance();
    }
    // The raw key text is enough for paths: snell keys never need escapes.
    std::string string() {
        std::string out;
        advance();  // opening quote
        while (!atEnd() && peek() != '"') {
            if (peek() == '\\') {
                out += peek();
                advance();
            }
            out += peek();
            advance();
        }
        advance();  // closing quote
        return out;
    }

    std::string_view text_;
    JsonLocations& out_;
    std::size_t pos_ = 0;
    int line_ = 1;
    int column_ = 1;
};

}  // namespace

JsonLocations locateJsonValues(std::string_view text) {
    JsonLocations out;
    Scanner(text, out).value("");
    return out;
}

TextPosition positionOfOffset(std::string_view text, std::size_t offset) {
    TextPosition p{1, 1};
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++p.line;
            p.column = 1;
        } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
            ++p.column;
        }
    }
    return p;
}

void checkJsonNesting(std::string_view text, const std::string& file) {
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\')
                ++i;  // the escaped character cannot end the string
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                const TextPosition p = positionOfOffset(text, i);
                throw UserError(SourceLocation{file, "", p.line, p.column},
                                "arrays and objects nested more than " +
                                    std::to_string(kMaxJsonDepth) + " deep (snell's limit)");
            }
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

}  // namespace snell
