// A small, strict JSON reader for scene files (RFC 8259; no comments, no
// trailing commas). Every value remembers its line so that errors can name
// the file, the line and the JSON path. Set-up only: it allocates freely.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/core/geometry.h"
#include "octoguard/core/result.h"

namespace octoguard::json {


struct Value {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Value> array;
  // An object's members in file order, keys unique: keys[i] names values[i].
  // (Two vectors rather than a vector of pairs: std::pair of the incomplete
  // Value is rejected by clang with libstdc++, while std::vector of an
  // incomplete type is allowed since C++17.)
  std::vector<std::string> keys;
  std::vector<Value> values;
  /// The 1-based line of the value in the parsed document; 0 for a value
  /// built in code (its errors then say "(line 0)").
  int line = 0;

  [[nodiscard]] const Value* Find(std::string_view key) const;
  [[nodiscard]] static const char* TypeName(Type t);
};

/// The most values one document may hold (its parsed tree is then at most
/// about 150 MB; docs/formats.md, "Limits").
inline constexpr std::size_t kMaxValues = 1000000;

/// Parses the whole text. Errors read "line L, column C: ...". A leading
/// UTF-8 byte-order mark is skipped; strings must be valid UTF-8 (\\u escapes
/// included: surrogates only in pairs).
Result<Value> Parse(std::string_view text);

/// The length of the valid UTF-8 sequence at the start of s, or 0 when it
/// is not one (overlong forms, surrogates and code points above U+10FFFF
/// are invalid).
std::size_t Utf8Length(std::string_view s);

/// Reading a parsed document with a JSON path, so that every error names the
/// file, the path, the line and what was expected ("scene.json:
/// robots[0].joints[2].upper (line 14): 400 is outside [-12.57, 12.57]: ...").
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[nodiscard]] Error Err(const std::string& path, const Value& v, const std::string& what) const;
  /// An object whose keys are all among `keys` (an unknown key is an error
  /// that lists the allowed ones).
  [[nodiscard]] std::optional<Error> Object(const std::string& path, const Value& v,
                                            std::initializer_list<const char*> keys) const;
  [[nodiscard]] Result<const Value*> Field(const std::string& path, const Value& obj, const char* key) const;
  /// A number in [lo, hi]; `hint` explains a value outside (units, ...).
  [[nodiscard]] Result<double> Number(const std::string& path, const Value& v, double lo, double hi,
                                      const char* hint) const;
  /// A whole number in [lo, hi] (|lo|, |hi| <= 2^53): never a silent cast.
  [[nodiscard]] Result<std::int64_t> Integer(const std::string& path, const Value& v, std::int64_t lo,
                                             std::int64_t hi, const char* hint) const;
  [[nodiscard]] Result<Vec3> Vector(const std::string& path, const Value& v, double lo, double hi,
                                         const char* hint) const;
  [[nodiscard]] Result<bool> Bool(const std::string& path, const Value& v) const;
  /// A non-empty string.
  [[nodiscard]] Result<std::string> String(const std::string& path, const Value& v) const;
  /// A name (docs/formats.md, "Names"): 1 to 256 bytes of UTF-8, no control
  /// characters, no leading or trailing white space; `forbidden` lists
  /// further characters it may not hold (e.g. "/," for a robot).
  [[nodiscard]] Result<std::string> Name(const std::string& path, const Value& v, const char* forbidden = "") const;
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Checks a name by the rules of Reader::Name; the reason, or empty.
std::string NameProblem(std::string_view name, const char* forbidden = "");

}  // namespace octoguard::json
