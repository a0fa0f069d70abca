#include "json.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace cobuild::sim::json {
namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  Value document() {
    Value value = parse_value(0);
    skip_space();
    if (at_ != text_.size()) fail("expected the end of the document");
    return value;
  }

 private:
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("JSON at offset " + std::to_string(at_) + ": " + what);
  }
  void skip_space() {
    while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_])))
      ++at_;
  }
  bool take(char c) {
    skip_space();
    if (at_ < text_.size() && text_[at_] == c) {
      ++at_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  bool word(const char* w) {
    const std::string_view view(w);
    if (text_.compare(at_, view.size(), view) != 0) return false;
    at_ += view.size();
    return true;
  }

  std::string parse_string() {
    expect('"');
    std::string out;
    while (at_ < text_.size() && text_[at_] != '"') {
      char c = text_[at_++];
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at_ >= text_.size()) break;
      c = text_[at_++];
      switch (c) {
        case 'n':
          out += '\n';
          break;
        case 't':
          out += '\t';
          break;
        case 'r':
          out += '\r';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'u': {
          unsigned code = 0;
          const auto result = std::from_chars(text_.data() + at_, text_.data() + at_ + 4, code, 16);
          if (at_ + 4 > text_.size() || result.ptr != text_.data() + at_ + 4)
            fail("bad \\u escape");
          at_ += 4;
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default:
          out += c;  // \" \\ \/
      }
    }
    if (at_ >= text_.size()) fail("unterminated string");
    ++at_;
    return out;
  }

  Value parse_value(int depth) {
    if (depth > kMaxDepth) fail("nested too deeply");
    skip_space();
    if (at_ >= text_.size()) fail("expected a value");
    const char c = text_[at_];
    if (c == '{') {
      ++at_;
      Value object = Value::object();
      if (take('}')) return object;
      do {
        skip_space();
        std::string key = parse_string();
        expect(':');
        object.fields.emplace_back(std::move(key), parse_value(depth + 1));
      } while (take(','));
      expect('}');
      return object;
    }
    if (c == '[') {
      ++at_;
      Value array = Value::array();
      if (take(']')) return array;
      do {
        array.items.push_back(parse_value(depth + 1));
      } while (take(','));
      expect(']');
      return array;
    }
    if (c == '"') return Value::of(parse_string());
    if (word("true")) return Value::of(true);
    if (word("false")) return Value::of(false);
    if (word("null")) return Value{};
    const std::size_t start = at_;
    while (at_ < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[at_])) ||
                                  std::string_view("+-.eE").find(text_[at_]) != std::string::npos))
      ++at_;
    if (at_ == start) fail("expected a value");
    return Value::number(text_.substr(start, at_ - start));
  }

  const std::string& text_;
  std::size_t at_ = 0;
};

bool plain(const Value& value) {
  return value.kind != Value::Kind::array && value.kind != Value::Kind::object;
}

void write_to(std::string& out, const Value& value, int indent) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  switch (value.kind) {
    case Value::Kind::null:
      out += "null";
      return;
    case Value::Kind::boolean:
      out += value.boolean ? "true" : "false";
      return;
    case Value::Kind::number:
      out += value.text;
      return;
    case Value::Kind::string:
      out += quoted(value.text);
      return;
    case Value::Kind::array: {
      bool inline_items = true;
      for (const Value& item : value.items)
        inline_items = inline_items && plain(item);
      out += '[';
      for (std::size_t i = 0; i < value.items.size(); ++i) {
        if (i > 0) out += inline_items ? ", " : ",";
        if (!inline_items) out += "\n" + pad + "  ";
        write_to(out, value.items[i], indent + 1);
      }
      if (!inline_items && !value.items.empty()) out += "\n" + pad;
      out += ']';
      return;
    }
    case Value::Kind::object:
      out += '{';
      for (std::size_t i = 0; i < value.fields.size(); ++i) {
        out += i > 0 ? ",\n" : "\n";
        out += pad + "  " + quoted(value.fields[i].first) + ": ";
        write_to(out, value.fields[i].second, indent + 1);
      }
      if (!value.fields.empty()) out += "\n" + pad;
      out += '}';
      return;
  }
}

}  // namespace

Value Value::of(bool value) {
  Value v;
  v.kind = Kind::boolean;
  v.boolean = value;
  return v;
}

Value Value::of(const std::string& value) {
  Value v;
  v.kind = Kind::string;
  v.text = value;
  return v;
}

Value Value::number(std::string text) {
  Value v;
  v.kind = Kind::number;
  v.text = std::move(text);
  return v;
}

Value Value::array(std::vector<Value> items) {
  Value v;
  v.kind = Kind::array;
  v.items = std::move(items);
  return v;
}

Value Value::object() {
  Value v;
  v.kind = Kind::object;
  return v;
}

Value& Value::add(const std::string& key, Value value) {
  fields.emplace_back(key, std::move(value));
  return *this;
}

const Value* Value::find(const std::string& key) const {
  for (const auto& [name, value] : fields) {
    if (name == key) return &value;
  }
  return nullptr;
}

Value parse(const std::string& text) {
  return Parser(text).document();
}

std::string write(const Value& value) {
  std::string out;
  write_to(out, value, 0);
  out += '\n';
  return out;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

const Value& field(const Value& object, const std::string& key, Value::Kind kind) {
  const Value* value = object.find(key);
  if (value == nullptr || value->kind != kind) {
    throw std::runtime_error("expected the field '" + key + "'");
  }
  return *value;
}

std::string string_field(const Value& object, const std::string& key) {
  return field(object, key, Value::Kind::string).text;
}

std::int64_t integer_field(const Value& object, const std::string& key) {
  const std::string& text = field(object, key, Value::Kind::number).text;
  std::int64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    throw std::runtime_error("expected a whole number in '" + key + "', got " + text);
  }
  return value;
}

std::uint64_t unsigned_field(const Value& object, const std::string& key) {
  const std::string& text = field(object, key, Value::Kind::number).text;
  std::uint64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    throw std::runtime_error("expected a non-negative whole number in '" + key + "', got " + text);
  }
  return value;
}

}  // namespace cobuild::sim::json
