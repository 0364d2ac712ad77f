// A small, strict JSON reader for scene files (RFC 8259; no comments, no
// trailing commas). Every value remembers its line so that errors can name
// the file, the line and the JSON path. Set-up only: it allocates freely.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/result.h"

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
  int line = 0;

  [[nodiscard]] const Value* Find(std::string_view key) const;
  [[nodiscard]] static const char* TypeName(Type t);
};

/// Parses the whole text. Errors read "line L, column C: ...".
Result<Value> Parse(std::string_view text);

}  // namespace octoguard::json
