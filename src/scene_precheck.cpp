// The pre-check of a scene's text before toml++ parses it (see scene_toml.hpp): valid UTF-8,
// ASCII outside strings and comments, and a bounded nesting of tables, keys and values. A small
// lexer of TOML's strings, comments, headers, keys and brackets: it never rejects valid TOML within
// the limits, and leaves every other syntax error to toml++.
#include <cstdint>
#include <string>
#include <vector>

#include "scene_toml.hpp"

namespace cobuild::sim::scene_detail {
namespace {

// Length of the UTF-8 sequence starting at `text[i]` (1-4), or 0 when it is not valid UTF-8
// (overlong forms, surrogates and code points above U+10FFFF are invalid).
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  std::uint32_t code = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    code = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    code = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    code = lead & 0x07u;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  const std::uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (code < smallest[length] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

std::string hex_byte(unsigned char byte) {
  const char* const digits = "0123456789ABCDEF";
  return std::string("0x") + digits[byte >> 4] + digits[byte & 0xF];
}

std::optional<TextProblem> check_utf8(std::string_view text) {
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_length(text, i);
    if (length == 0) {
      return TextProblem{line, "expected UTF-8 text, got the byte " +
                                   hex_byte(static_cast<unsigned char>(text[i])) +
                                   " (save the file as UTF-8)"};
    }
    if (text[i] == '\n') ++line;
    i += length;
  }
  return std::nullopt;
}

class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {
    // A UTF-8 byte order mark at the start is allowed (toml++ skips it).
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
  }

  std::optional<TextProblem> run() {
    while (!problem_ && pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        newline();
      } else if (c == '#') {
        skip_comment();
      } else if (c == '"' || c == '\'') {
        skip_string();
      } else if (static_cast<unsigned char>(c) >= 0x80) {
        fail_non_ascii();
      } else if (mode_ == Mode::line_start) {
        line_start(c);
      } else if (mode_ == Mode::key) {
        key(c);
      } else {
        value(c);
      }
    }
    return problem_;
  }

 private:
  enum class Mode { line_start, key, value };

  void newline() {
    ++line_;
    ++pos_;
    if (containers_.empty()) mode_ = Mode::line_start;
  }

  void line_start(char c) {
    if (c == '[') {
      header();
      return;
    }
    if (c != ' ' && c != '\t' && c != '\r') start_key(table_depth_);
    if (mode_ == Mode::line_start) ++pos_;
  }

  // `[a.b.c]` or `[[a.b]]`: the table's depth is its number of dotted parts.
  void header() {
    ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '[') ++pos_;
    int parts = 1;
    while (!problem_ && pos_ < text_.size() && text_[pos_] != ']' && text_[pos_] != '\n') {
      const char c = text_[pos_];
      if (c == '"' || c == '\'') {
        skip_string();
        continue;
      }
      if (static_cast<unsigned char>(c) >= 0x80) {
        fail_non_ascii();
        return;
      }
      if (c == '.') check_depth(++parts);
      ++pos_;
    }
    for (int closing = 0; closing < 2 && pos_ < text_.size() && text_[pos_] == ']'; ++closing)
      ++pos_;
    table_depth_ = parts;
  }

  void start_key(int base) {
    mode_ = Mode::key;
    key_depth_ = base + 1;
    check_depth(key_depth_);
  }

  void key(char c) {
    if (c == '.') {
      check_depth(++key_depth_);
    } else if (c == '=') {
      mode_ = Mode::value;
      value_depth_ = key_depth_;
    } else if (c == '}' && !containers_.empty()) {
      close();  // an empty inline table, or a trailing key toml++ will reject
      return;
    }
    ++pos_;
  }

  void value(char c) {
    if (c == '[' || c == '{') {
      containers_.push_back({c, value_depth_ + 1});
      check_depth(value_depth_ + 1);
      if (c == '{') {
        start_key(value_depth_);
      } else {
        value_depth_ += 1;
      }
    } else if (c == ']' || c == '}') {
      close();
      return;
    } else if (c == ',' && !containers_.empty() && containers_.back().bracket == '{') {
      start_key(containers_.back().depth - 1);
    }
    ++pos_;
  }

  void close() {
    ++pos_;
    if (!containers_.empty()) containers_.pop_back();
    mode_ = Mode::value;
    value_depth_ = containers_.empty() ? table_depth_ : containers_.back().depth;
  }

  void skip_comment() {
    while (pos_ < text_.size() && text_[pos_] != '\n')
      ++pos_;
  }

  // A basic or literal string, single- or multi-line; its contents may be any UTF-8.
  void skip_string() {
    const char quote = text_[pos_];
    const bool multi_line = text_.substr(pos_, 3) == std::string(3, quote);
    pos_ += multi_line ? 3 : 1;
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\\' && quote == '"') {
        pos_ += 2;  // an escape; an escaped newline is counted by the next pass
        if (pos_ <= text_.size() && text_[pos_ - 1] == '\n') ++line_;
        continue;
      }
      if (c == '\n') {
        if (!multi_line) return;  // unterminated: toml++ says so
        ++line_;
      } else if (c == quote) {
        if (!multi_line) {
          ++pos_;
          return;
        }
        if (text_.substr(pos_, 3) == std::string(3, quote)) {
          pos_ += 3;
          // Up to two more quotes belong to the string ("""a"""" ends in a quote).
          for (int extra = 0; extra < 2 && pos_ < text_.size() && text_[pos_] == quote; ++extra)
            ++pos_;
          return;
        }
      }
      ++pos_;
    }
  }

  void check_depth(int depth) {
    if (depth > kMaxTomlNesting && !problem_) {
      problem_ = TextProblem{
          line_, "expected tables, keys, arrays and inline tables nested at most " +
                     std::to_string(kMaxTomlNesting) + " levels deep (cobuild's limit), got more"};
    }
  }

  void fail_non_ascii() {
    const std::size_t length = utf8_length(text_, pos_);
    const std::string character(text_.substr(pos_, length == 0 ? 1 : length));
    problem_ = TextProblem{line_,
                           "expected ASCII outside strings and comments (TOML keys, numbers "
                           "and punctuation), got '" +
                               character + "'; put units and notes in a # comment"};
  }

  struct Container {
    char bracket;
    int depth;
  };

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  Mode mode_ = Mode::line_start;
  int table_depth_ = 0;
  int key_depth_ = 0;
  int value_depth_ = 0;
  std::vector<Container> containers_;
  std::optional<TextProblem> problem_;
};

}  // namespace

std::optional<TextProblem> find_unsafe_toml(std::string_view text) {
  if (auto problem = check_utf8(text)) return problem;
  return Lexer(text).run();
}

}  // namespace cobuild::sim::scene_detail
