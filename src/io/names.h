// The scene file's name rules (docs/formats.md, "Names") and the UTF-8
// decoder behind them, shared by the JSON reader (json::Reader::Name,
// json::NameProblem) and the URDF import, so that a name either reader
// accepts can be written as a scene and read back. Private to src/io;
// header-only so that octoguard::urdf, which octoguard::io links, needs no
// link back to octoguard::io.
#pragma once

#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace octoguard::names {

/// The length of the valid UTF-8 sequence at the start of s, or 0 when it is
/// not one (overlong forms, surrogates and code points above U+10FFFF are
/// invalid).
inline std::size_t Utf8Length(std::string_view s) {
  if (s.empty()) return 0;
  const auto b0 = static_cast<unsigned char>(s[0]);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned cp = 0, min = 0;
  if ((b0 & 0xE0) == 0xC0) n = 2, cp = b0 & 0x1Fu, min = 0x80;
  else if ((b0 & 0xF0) == 0xE0) n = 3, cp = b0 & 0x0Fu, min = 0x800;
  else if ((b0 & 0xF8) == 0xF0) n = 4, cp = b0 & 0x07u, min = 0x10000;
  else return 0;
  if (s.size() < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[k]);
    if ((b & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b & 0x3Fu);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;  // overlong, too large, surrogate
  return n;
}

/// The reason the name breaks the rules, or empty: not empty, at most 256
/// bytes, no control characters, none of `forbidden`, valid UTF-8, no space
/// at either end.
inline std::string NameProblem(std::string_view name, const char* forbidden) {
  if (name.empty()) return "a name may not be empty";
  if (name.size() > 256) return "a name is at most 256 bytes, this one has " + std::to_string(name.size());
  for (std::size_t i = 0; i < name.size();) {
    const auto u = static_cast<unsigned char>(name[i]);
    if (u < 0x20 || u == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "0x%02x", static_cast<unsigned>(u));
      return std::string("a name may not hold control characters (byte ") + b + " at offset " + std::to_string(i) + ")";
    }
    if (std::strchr(forbidden, name[i]) && name[i] != '\0')
      return std::string("a name here may not contain '") + name[i] + "'";
    const std::size_t n = Utf8Length(name.substr(i));
    if (n == 0) return "a name must be valid UTF-8 (offset " + std::to_string(i) + ")";
    i += n;
  }
  if (name.front() == ' ' || name.back() == ' ') return "a name may not begin or end with a space";
  return "";
}

}  // namespace octoguard::names
