// The strict JSON reader: see include/octoguard/json.h.
#include "octoguard/json.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace octoguard::json {

const Value* Value::Find(std::string_view key) const {
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] == key) return &values[i];
  return nullptr;
}

const char* Value::TypeName(Type t) {
  switch (t) {
    case Type::kNull: return "null";
    case Type::kBool: return "a boolean";
    case Type::kNumber: return "a number";
    case Type::kString: return "a string";
    case Type::kArray: return "an array";
    case Type::kObject: return "an object";
  }
  return "?";
}

namespace {

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  Result<Value> Document() {
    Value v;
    if (!ParseValue(v, 0)) return Error{err_};
    Space();
    if (i_ != s_.size()) return Fail("unexpected text after the JSON value");
    return v;
  }

 private:
  Error Fail(const std::string& what) {
    SetError(what);
    return Error{err_};
  }
  bool SetError(const std::string& what) {
    if (err_.empty()) {
      int col = 1;
      for (std::size_t k = i_; k > 0 && s_[k - 1] != '\n'; --k) ++col;
      err_ = "line " + std::to_string(line_) + ", column " + std::to_string(col) + ": " + what;
    }
    return false;
  }
  void Space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) {
      if (s_[i_] == '\n') ++line_;
      ++i_;
    }
  }
  bool Literal(std::string_view word) {
    if (s_.substr(i_, word.size()) != word) return SetError("invalid literal");
    i_ += word.size();
    return true;
  }
  bool ParseValue(Value& v, int depth) {
    if (depth > 64) return SetError("nesting deeper than 64 levels");
    Space();
    if (i_ >= s_.size()) return SetError("unexpected end of file, expected a value");
    v.line = line_;
    const char c = s_[i_];
    if (c == '{') return ParseObject(v, depth);
    if (c == '[') return ParseArray(v, depth);
    if (c == '"') {
      v.type = Value::Type::kString;
      return ParseString(v.string);
    }
    if (c == 't') {
      v.type = Value::Type::kBool;
      v.boolean = true;
      return Literal("true");
    }
    if (c == 'f') {
      v.type = Value::Type::kBool;
      return Literal("false");
    }
    if (c == 'n') return Literal("null");
    if (c == '-' || (c >= '0' && c <= '9')) return ParseNumber(v);
    return SetError(std::string("unexpected character '") + c + "'");
  }
  bool ParseNumber(Value& v) {
    // JSON grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t start = i_;
    if (s_[i_] == '-') ++i_;
    if (i_ < s_.size() && s_[i_] == '0') {
      ++i_;
    } else if (i_ < s_.size() && s_[i_] >= '1' && s_[i_] <= '9') {
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    } else {
      return SetError("invalid number");
    }
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_]))) return SetError("invalid number");
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (i_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[i_]))) return SetError("invalid number");
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    double x = 0;
    const auto r = std::from_chars(s_.data() + start, s_.data() + i_, x);
    if (r.ec != std::errc() || !std::isfinite(x)) return SetError("number out of range");
    v.type = Value::Type::kNumber;
    v.number = x;
    return true;
  }
  bool ParseString(std::string& out) {
    ++i_;  // opening quote
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return true;
      if (c == '\n' || static_cast<unsigned char>(c) < 0x20) return SetError("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i_ + 4 > s_.size()) return SetError("bad \\u escape");
          unsigned cp = 0;
          const auto r = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, cp, 16);
          if (r.ec != std::errc() || r.ptr != s_.data() + i_ + 4) return SetError("bad \\u escape");
          i_ += 4;
          if (cp < 0x80) {
            out += static_cast<char>(cp);
          } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
          }
          break;
        }
        default: return SetError("bad escape in a string");
      }
    }
    return SetError("unterminated string");
  }
  bool ParseArray(Value& v, int depth) {
    v.type = Value::Type::kArray;
    ++i_;
    Space();
    if (i_ < s_.size() && s_[i_] == ']') {
      ++i_;
      return true;
    }
    while (true) {
      Value item;
      if (!ParseValue(item, depth + 1)) return false;
      v.array.push_back(std::move(item));
      const Next n = AfterItem(']', "an array");
      if (n != Next::kMore) return n == Next::kClosed;
    }
  }
  // After an array item or object member: ',' (more), the closing bracket
  // (done), or an error naming what was being read.
  enum class Next { kMore, kClosed, kError };
  Next AfterItem(char close, const char* what) {
    Space();
    if (i_ >= s_.size()) {
      SetError(std::string("unexpected end of file in ") + what);
      return Next::kError;
    }
    const char c = s_[i_];
    if (c != ',' && c != close) {
      SetError(std::string("expected ',' or '") + close + "' in " + what);
      return Next::kError;
    }
    ++i_;
    return c == ',' ? Next::kMore : Next::kClosed;
  }
  bool ParseObject(Value& v, int depth) {
    v.type = Value::Type::kObject;
    ++i_;
    Space();
    if (i_ < s_.size() && s_[i_] == '}') {
      ++i_;
      return true;
    }
    while (true) {
      Space();
      if (i_ >= s_.size() || s_[i_] != '"') return SetError("expected a key in double quotes");
      std::string key;
      if (!ParseString(key)) return false;
      if (v.Find(key)) return SetError("duplicate key \"" + key + "\"");
      Space();
      if (i_ >= s_.size() || s_[i_] != ':') return SetError("expected ':' after a key");
      ++i_;
      Value item;
      if (!ParseValue(item, depth + 1)) return false;
      v.keys.push_back(std::move(key));
      v.values.push_back(std::move(item));
      const Next n = AfterItem('}', "an object");
      if (n != Next::kMore) return n == Next::kClosed;
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::string err_;
};

}  // namespace

Result<Value> Parse(std::string_view text) { return Parser(text).Document(); }

}  // namespace octoguard::json
