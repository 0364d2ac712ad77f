// Value-or-error result for set-up calls. The per-cycle path never throws;
// set-up functions (creating primitives, loading scenes) return Result<T>.
#pragma once

#include <cstdio>
#include <string>
#include <utility>
#include <variant>

namespace octoguard {

/// A number in an error message: 10 significant digits ("%.10g").
inline std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

/// A user-facing error: what went wrong, in words a user can act on.
struct Error {
  std::string message;
  bool budget = false;  ///< the resource budget was reached (X7), not a malformed input
};

/// Holds either a T or an Error. Check ok() before value().
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}            // NOLINT(implicit)
  Result(Error error) : v_(std::move(error)) {}        // NOLINT(implicit)

  [[nodiscard]] bool ok() const noexcept { return v_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }

  /// @pre ok()
  [[nodiscard]] const T& value() const& { return std::get<0>(v_); }
  [[nodiscard]] T& value() & { return std::get<0>(v_); }
  [[nodiscard]] T&& value() && { return std::get<0>(std::move(v_)); }
  /// @pre !ok()
  [[nodiscard]] const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace octoguard
