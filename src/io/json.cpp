// The strict JSON reader: see include/octoguard/io/json.h.
#include "octoguard/io/json.h"

#include "names.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <unordered_set>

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

std::size_t Utf8Length(std::string_view s) { return names::Utf8Length(s); }

namespace {

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}

  Result<Value> Document() {
    // A UTF-8 byte-order mark is allowed and skipped (RFC 8259, section 8.1).
    if (s_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;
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
    if (++values_ > kMaxValues) return SetError("more than " + std::to_string(kMaxValues) + " values in one document");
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
      if (static_cast<unsigned char>(c) >= 0x80) {  // a multi-byte UTF-8 sequence, checked
        const std::size_t n = Utf8Length(s_.substr(i_ - 1));
        if (n == 0) return SetError("invalid UTF-8 in a string");
        out.append(s_.substr(i_ - 1, n));
        i_ += n - 1;
        continue;
      }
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
          unsigned cp = 0;
          if (!Hex4(&cp)) return SetError("bad \\u escape");
          if (cp >= 0xD800 && cp <= 0xDBFF) {  // a high surrogate: its low half must follow
            unsigned lo = 0;
            if (s_.substr(i_, 2) != "\\u" || (i_ += 2, !Hex4(&lo)) || lo < 0xDC00 || lo > 0xDFFF)
              return SetError("unpaired UTF-16 surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            return SetError("unpaired UTF-16 surrogate in a \\u escape");
          }
          AppendUtf8(cp, out);
          break;
        }
        default: return SetError("bad escape in a string");
      }
    }
    return SetError("unterminated string");
  }
  bool Hex4(unsigned* cp) {
    if (i_ + 4 > s_.size()) return false;
    const auto r = std::from_chars(s_.data() + i_, s_.data() + i_ + 4, *cp, 16);
    if (r.ec != std::errc() || r.ptr != s_.data() + i_ + 4) return false;
    i_ += 4;
    return true;
  }
  static void AppendUtf8(unsigned cp, std::string& out) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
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
    std::unordered_set<std::string> seen;  // duplicate keys in O(n) expected, not O(n^2)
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
      if (!seen.insert(key).second) return SetError("duplicate key \"" + key + "\"");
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
  std::size_t values_ = 0;
  std::string err_;
};

}  // namespace

Result<Value> Parse(std::string_view text) { return Parser(text).Document(); }


Error Reader::Err(const std::string& path, const Value& v, const std::string& what) const {
  return Error{file_ + ": " + path + " (line " + std::to_string(v.line) + "): " + what};
}

std::optional<Error> Reader::Object(const std::string& path, const Value& v,
                                    std::initializer_list<const char*> keys) const {
  if (v.type != Value::Type::kObject)
    return Err(path, v, std::string("expected an object, got ") + Value::TypeName(v.type));
  for (std::size_t i = 0; i < v.keys.size(); ++i) {
    const std::string& k = v.keys[i];
    if (std::none_of(keys.begin(), keys.end(), [&](const char* a) { return k == a; })) {
      std::string list;
      for (const char* a : keys) list += std::string(list.empty() ? "" : ", ") + a;
      return Err(path + "." + k, v.values[i], "unknown key \"" + k + "\" (expected one of: " + list + ")");
    }
  }
  return std::nullopt;
}

Result<const Value*> Reader::Field(const std::string& path, const Value& obj, const char* key) const {
  const Value* v = obj.Find(key);
  if (!v) return Err(path, obj, std::string("missing field \"") + key + "\"");
  return v;
}

Result<double> Reader::Number(const std::string& path, const Value& v, double lo, double hi, const char* hint) const {
  if (v.type != Value::Type::kNumber)
    return Err(path, v, std::string("expected a number, got ") + Value::TypeName(v.type));
  if (v.number < lo || v.number > hi)
    return Err(path, v,
               Num(v.number) + " is outside [" + Num(lo) + ", " + Num(hi) + "]" + (hint ? std::string(": ") + hint : ""));
  return v.number;
}

Result<std::int64_t> Reader::Integer(const std::string& path, const Value& v, std::int64_t lo, std::int64_t hi,
                                     const char* hint) const {
  auto x = Number(path, v, static_cast<double>(lo), static_cast<double>(hi), hint);
  if (!x) return x.error();
  if (x.value() != std::floor(x.value())) return Err(path, v, Num(x.value()) + " is not a whole number");
  return static_cast<std::int64_t>(x.value());  // in range: checked above
}

Result<Vec3> Reader::Vector(const std::string& path, const Value& v, double lo, double hi, const char* hint) const {
  if (v.type != Value::Type::kArray || v.array.size() != 3) return Err(path, v, "expected an array of 3 numbers");
  Vec3 out = Vec3::Zero();
  for (int i = 0; i < 3; ++i) {
    auto x = Number(path + "[" + std::to_string(i) + "]", v.array[i], lo, hi, hint);
    if (!x) return x.error();
    out[i] = x.value();
  }
  return out;
}

Result<bool> Reader::Bool(const std::string& path, const Value& v) const {
  if (v.type != Value::Type::kBool) return Err(path, v, std::string("expected true or false, got ") + Value::TypeName(v.type));
  return v.boolean;
}

Result<std::string> Reader::String(const std::string& path, const Value& v) const {
  if (v.type != Value::Type::kString) return Err(path, v, std::string("expected a string, got ") + Value::TypeName(v.type));
  if (v.string.empty()) return Err(path, v, "expected a non-empty string");
  return v.string;
}

std::string NameProblem(std::string_view name, const char* forbidden) { return names::NameProblem(name, forbidden); }

Result<std::string> Reader::Name(const std::string& path, const Value& v, const char* forbidden) const {
  auto s = String(path, v);
  if (!s) return s;
  if (const std::string why = NameProblem(s.value(), forbidden); !why.empty())
    return Err(path, v, "\"" + s.value() + "\": " + why);
  return s;
}

}  // namespace octoguard::json
