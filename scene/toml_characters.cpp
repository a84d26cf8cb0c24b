#include "scene/toml_characters.hpp"

#include "scene/scene.hpp"

#include <cstdint>
#include <cstdio>

namespace rolldem::scene {
namespace {

// One decoded UTF-8 sequence: its code point and byte length, or length 0 if malformed
// (overlong forms, surrogates, > U+10FFFF and truncated sequences included).
struct CodePoint {
  char32_t value = 0;
  std::size_t length = 0;
};

CodePoint decode(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80)
    return {b0, 1};
  std::size_t n = 0;
  char32_t cp = 0, min = 0;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
    cp = b0 & 0x1F;
    min = 0x80;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    cp = b0 & 0x0F;
    min = 0x800;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    cp = b0 & 0x07;
    min = 0x10000;
  } else
    return {};
  if (i + n > s.size())
    return {};
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80)
      return {};
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
    return {};
  return {cp, n};
}

enum class State { Normal, Comment, Basic, Literal, MultiBasic, MultiLiteral };

class Scanner {
public:
  Scanner(std::string_view text, const std::string& source) : s_(text), source_(source) {}

  void run() {
    State state = State::Normal;
    bool after_line_end_backslash = false; // in a multi-line basic string
    if (s_.substr(0, 3) == "\xEF\xBB\xBF")
      i_ = 3; // a byte-order mark is allowed (and skipped by toml++)
    while (i_ < s_.size()) {
      const CodePoint c = decode(s_, i_);
      if (c.length == 0)
        fail("malformed UTF-8 (a scene file must be UTF-8 text)");
      const char32_t ch = c.value;
      switch (state) {
      case State::Normal:
        state = normal(ch);
        break;
      case State::Comment:
        if (ch == '\n') {
          state = State::Normal;
          normal(ch);
        }
        break;
      case State::Basic:
        if (ch == '\\') {
          advance(c);
          if (i_ >= s_.size())
            return;
          continue_escape(false);
          continue;
        }
        if (ch == '"' || ch == '\n')
          state = State::Normal;
        break;
      case State::Literal:
        if (ch == '\'' || ch == '\n')
          state = State::Normal;
        break;
      case State::MultiBasic:
        if (after_line_end_backslash) {
          if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n')
            break;
          after_line_end_backslash = false;
          if (ch >= 0x80)
            fail(hex(ch) + " right after a line-ending backslash in a multi-line string (write it "
                           "as a \\u escape)");
        }
        if (ch == '\\') {
          advance(c);
          if (i_ >= s_.size())
            return;
          const char next = s_[i_];
          if (next == ' ' || next == '\t' || next == '\r' || next == '\n')
            after_line_end_backslash = true;
          else
            continue_escape(true);
          continue;
        }
        if (ch == '"' && closes_triple('"')) {
          state = State::Normal;
          continue;
        }
        break;
      case State::MultiLiteral:
        if (ch == '\'' && closes_triple('\'')) {
          state = State::Normal;
          continue;
        }
        break;
      }
      advance(c);
    }
  }

private:
  // Outside strings and comments. A quote opens a string only where TOML can start one: a key
  // (line start, after '{' or an inline table's ',', or after '.' in a dotted key) or a value
  // (after '=', '[' or ','). Elsewhere ("0\"...") toml++ reads the quote as part of a bare token
  // and classifies the characters after it, so they must stay under the ASCII rule.
  State normal(char32_t ch) {
    if (ch >= 0x80)
      fail(hex(ch) + " outside a string or comment (TOML allows only ASCII between keys and "
                     "values)");
    // Inside a bare value (a number, date, true...) toml++ reads on to a value terminator, so
    // '=', '[', '{' and quotes there are part of the token, not structure.
    if (in_value_token_) {
      const bool ends = ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == ',' ||
                        ch == ']' || ch == '}' || ch == '#';
      if (!ends)
        return State::Normal;
      in_value_token_ = false;
    }
    if (ch == ' ' || ch == '\t' || ch == '\r')
      return State::Normal;
    const char prev = prev_;
    prev_ = static_cast<char>(ch);
    switch (ch) {
    case '#':
      prev_ = '\n';
      return State::Comment; // the comment's newline comes back here
    case '\n':
      if (open_.empty())
        key_context_ = true;
      return State::Normal;
    case '=':
      key_context_ = false;
      return State::Normal;
    case '[':
      if (!key_context_)
        open_.push_back('[');
      return State::Normal;
    case '{':
      open_.push_back('{');
      key_context_ = true;
      return State::Normal;
    case ']':
    case '}':
      if (!key_context_ || ch == '}') {
        if (!open_.empty())
          open_.pop_back();
      }
      return State::Normal;
    case ',':
      key_context_ = !open_.empty() && open_.back() == '{';
      return State::Normal;
    case '"':
    case '\'': {
      const bool opens = prev == '\n' || prev == '=' || prev == '[' || prev == ',' || prev == '{' ||
                         (prev == '.' && key_context_);
      if (!opens)
        return State::Normal;
      if (ch == '"')
        return opens_triple('"') ? State::MultiBasic : State::Basic;
      return opens_triple('\'') ? State::MultiLiteral : State::Literal;
    }
    default:
      in_value_token_ = !key_context_;
      return State::Normal;
    }
  }
  void advance(const CodePoint& c) {
    if (s_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else
      ++column_;
    i_ += c.length;
  }
  // The escaped character after a backslash is skipped whole (it may be a quote). Every TOML
  // escape is ASCII; toml++ 3.3 asks its whitespace question of the character after a backslash in
  // a multi-line string, so a non-ASCII one is refused there.
  void continue_escape(bool multi_line) {
    const CodePoint c = decode(s_, i_);
    if (c.length == 0)
      fail("malformed UTF-8 (a scene file must be UTF-8 text)");
    if (multi_line && c.value >= 0x80)
      fail(hex(c.value) + " after a backslash is not a TOML escape");
    advance(c);
  }
  // At a quote in Normal state: "''' or \"\"\" opens a multi-line string. Consumes the opener.
  bool opens_triple(char q) {
    const bool triple = i_ + 2 < s_.size() && s_[i_ + 1] == q && s_[i_ + 2] == q;
    if (triple) {
      column_ += 2;
      i_ += 2;
    }
    return triple;
  }
  // At a quote inside a multi-line string: three of them close it, and up to two more quotes
  // right before the closer belong to the content (TOML 1.0). Consumes the closer.
  bool closes_triple(char q) {
    std::size_t n = 0;
    while (i_ + n < s_.size() && s_[i_ + n] == q && n < 5)
      ++n;
    if (n < 3)
      return false;
    column_ += static_cast<int>(n);
    i_ += n;
    return true;
  }
  static std::string hex(char32_t ch) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "character U+%04X", static_cast<unsigned>(ch));
    return buf;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw SceneError(source_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) + ": " +
                     what);
  }

  std::string_view s_;
  const std::string& source_;
  std::size_t i_ = 0;
  char prev_ = '\n';            // the last character outside strings and comments, blanks skipped
  bool key_context_ = true;     // a key may come next (not a value)
  bool in_value_token_ = false; // inside a bare value, up to its terminator
  std::string open_;            // the arrays and inline tables open in value context
  int line_ = 1, column_ = 1;
};

} // namespace

void check_toml_characters(std::string_view text, const std::string& source_name) {
  Scanner(text, source_name).run();
}

} // namespace rolldem::scene
