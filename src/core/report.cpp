// Event formatting: see include/octoguard/report.h.
#include "octoguard/report.h"

#include <cstdio>

namespace octoguard {
namespace {

std::string Fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string Subject(const Monitor& m, const MonitorEvent& e) {
  if (e.joint >= 0) return m.JointNames().at(e.joint);
  if (e.a >= 0) return m.PrimitiveName(e.a);
  return "-";
}

}  // namespace

std::string FormatEventText(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e) {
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
      s += Subject(m, e) + "  " + e.detail;
      break;
  }
  return s;
}

std::string FormatEventJson(const Monitor& m, std::uint64_t cycle, const MonitorEvent& e) {
  std::string s = "{\"cycle\":" + std::to_string(cycle) + ",\"kind\":" + JsonString(ToString(e.kind));
  if (e.kind == MonitorEventKind::kImminentCollision) {
    s += ",\"a\":" + JsonString(m.PrimitiveName(e.a)) + ",\"b\":" + JsonString(m.PrimitiveName(e.b)) +
         ",\"distance_m\":" + Fmt("%.17g", e.distance_m) + ",\"clearance_m\":" + Fmt("%.17g", e.clearance_m);
  } else {
    s += ",\"subject\":" + JsonString(Subject(m, e)) + ",\"detail\":" + JsonString(e.detail) +
         ",\"value\":" + Fmt("%.17g", e.value) + ",\"bound\":" + Fmt("%.17g", e.bound);
  }
  return s + "}";
}

}  // namespace octoguard
