// Event formatting: see include/octoguard/io/report.h.
#include "octoguard/io/report.h"

#include <cstdio>

namespace octoguard {
namespace {

std::string Fmt(const char* f, double x) {
  char b[320];  // "%.6f" of -DBL_MAX is 317 characters: no double is cut short
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string Subject(const Monitor& m, const MonitorEvent& e) {
  if (e.joint >= 0) return m.JointNames().at(e.joint);
  if (e.a >= 0) return m.PrimitiveName(e.a);
  return "-";
}

// The value with its unit, e.g. "0.92 m/s".
std::string WithUnit(const char* f, double x, const char* unit) {
  // An if, not a conditional operator: clang 19 records no MC/DC test vector
  // for this decision as the condition of a ?: (executed 2 330 times, "None").
  std::string s = Fmt(f, x);
  if (unit && *unit) s += std::string(" ") + unit;
  return s;
}

}  // namespace

std::string JsonQuote(std::string_view s) {
  std::string o = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      case '\b': o += "\\b"; break;
      case '\f': o += "\\f"; break;
      default:
        if (u < 0x20 || u == 0x7F) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(u));
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

std::string CommentSafe(std::string_view s) {
  std::string o(s);
  for (std::size_t at = o.find("*/"); at != std::string::npos; at = o.find("*/", at)) o.replace(at, 2, "* /");
  return o;
}

std::string EscapeLine(std::string_view s) {
  std::string o;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\') o += "\\\\";
    else if (c == '\n') o += "\\n";
    else if (c == '\r') o += "\\r";
    else if (c == '\t') o += "\\t";
    else if (u < 0x20 || u == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned>(u));
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

std::string FormatEventText(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e) {
  std::string s = "cycle " + std::to_string(cycle) + "  " + ToString(e.kind) + "  ";
  switch (e.kind) {
    case MonitorEventKind::kImminentCollision:
      s += EscapeLine(m.PrimitiveName(e.a)) + " <-> " + EscapeLine(m.PrimitiveName(e.b)) + "  gap " +
           Fmt("%.6f", e.distance_m) + " m, required separation " + Fmt("%.6f", e.clearance_m) + " m";
      break;
    case MonitorEventKind::kSpeedBound:
      s += EscapeLine(Subject(m, e)) + "  " + e.detail + ": " + WithUnit("%.6g", e.value, e.unit) + " > bound " +
           WithUnit("%.6g", e.bound, e.unit);
      break;
    case MonitorEventKind::kInputFault:
      s += EscapeLine(Subject(m, e)) + "  " + e.detail + " (" + WithUnit("%.17g", e.value, e.unit) + ")";
      break;
    case MonitorEventKind::kOutsideWorkspace:
    case MonitorEventKind::kIndexBudget:
      s += EscapeLine(Subject(m, e)) + "  " + e.detail;
      break;
    case MonitorEventKind::kDeadline:
      s += "-  " + std::string(e.detail) + ": " + WithUnit("%.9g", e.value, e.unit) + " > deadline " +
           WithUnit("%.9g", e.bound, e.unit);
      break;
  }
  return s;
}

std::string FormatEventJson(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e) {
  std::string s = "{\"cycle\":" + std::to_string(cycle) + ",\"kind\":" + JsonQuote(ToString(e.kind));
  if (e.kind == MonitorEventKind::kImminentCollision) {
    s += ",\"a\":" + JsonQuote(m.PrimitiveName(e.a)) + ",\"b\":" + JsonQuote(m.PrimitiveName(e.b)) +
         ",\"gap_m\":" + Fmt("%.17g", e.distance_m) + ",\"required_separation_m\":" + Fmt("%.17g", e.clearance_m);
  } else {
    s += ",\"subject\":" + JsonQuote(Subject(m, e)) + ",\"detail\":" + JsonQuote(e.detail) +
         ",\"value\":" + Fmt("%.17g", e.value) + ",\"bound\":" + Fmt("%.17g", e.bound) + ",\"unit\":" + JsonQuote(e.unit);
  }
  return s + "}";
}

std::string FormatEventRecord(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e) {
  std::string s = "cycle " + std::to_string(cycle) + "  " + ToString(e.kind) + "  ";
  switch (e.kind) {
    case MonitorEventKind::kImminentCollision:
      s += m.PrimitiveName(e.a) + " <-> " + m.PrimitiveName(e.b) + "  distance " + Fmt("%.6f", e.distance_m) +
           " m  clearance " + Fmt("%.6f", e.clearance_m) + " m";
      break;
    case MonitorEventKind::kSpeedBound:
      s += Subject(m, e) + "  " + e.detail + ": " + Fmt("%.6g", e.value) + " > " + Fmt("%.6g", e.bound);
      break;
    case MonitorEventKind::kInputFault:
      s += Subject(m, e) + "  " + e.detail + " (" + Fmt("%.17g", e.value) + ")";
      break;
    case MonitorEventKind::kOutsideWorkspace:
    case MonitorEventKind::kIndexBudget:
      s += Subject(m, e) + "  " + e.detail;
      break;
    case MonitorEventKind::kDeadline:
      s += "-  " + std::string(e.detail) + ": " + Fmt("%.9g", e.value) + " > " + Fmt("%.9g", e.bound);
      break;
  }
  return s;
}

}  // namespace octoguard
