// The interactive replay page (include/octoguard/io/replay_page.h). three.js
// and its OrbitControls are read from Debian's libjs-three (the folder
// OCTOGUARD_THREE_DIR, set at configure time) and inlined with their licence;
// the page's own script (src/io/replay_page.js) is compiled in.
#include "octoguard/io/replay_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "octoguard/core/monitor.h"
#include "octoguard/io/picture.h"  // XmlEscape
#include "octoguard/io/report.h"
#include "generated/replay_page_js.h"  // kReplayPageJs, from src/io/replay_page.js

namespace octoguard {
namespace {

#ifdef OCTOGUARD_THREE_DIR
const char* const kThreeDir = OCTOGUARD_THREE_DIR;
#else
const char* const kThreeDir = "";
#endif

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A number with 5 decimals, trailing zeros dropped ("0.1", "-2", "0.00012").
void Num(std::string* out, double v) {
  if (!std::isfinite(v)) {
    *out += "0";
    return;
  }
  char b[320];  // "%.5f" of -DBL_MAX is 316 characters: no double is cut short
  std::snprintf(b, sizeof b, "%.5f", v);
  std::string s(b);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  *out += s;
}

void Vec(std::string* out, const Vec3& v) {
  Num(out, v.x());
  *out += ',';
  Num(out, v.y());
  *out += ',';
  Num(out, v.z());
}

// The numbers that place a primitive: a sphere's centre, a capsule's ends,
// a box's centre and its rotation as a quaternion (w, x, y, z).
void Placement(std::string* out, const Primitive& p) {
  *out += '[';
  Vec(out, p.a);
  if (p.kind == CoreKind::kSegment) {
    *out += ',';
    Vec(out, p.b);
  } else if (p.kind == CoreKind::kBox) {
    const Eigen::Quaterniond q(p.R);
    *out += ',';
    Num(out, q.w());
    *out += ',';
    Num(out, q.x());
    *out += ',';
    Num(out, q.y());
    *out += ',';
    Num(out, q.z());
  }
  *out += ']';
}

void CellJson(std::string* out, const Cell& c) {
  *out += '[';
  Vec(out, c.lo);
  *out += ',';
  Num(out, c.edge);
  *out += ']';
}

// </script> must not end the data block early.
std::string ScriptSafe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 2)) s.replace(at, 2, "<\\/");
  return s;
}

}  // namespace

std::uint64_t ReplayStride(std::uint64_t cycles) {
  return std::max<std::uint64_t>(1, (cycles + kReplayFramesWithoutEvents - 1) / kReplayFramesWithoutEvents);
}

bool ReplayPagesAvailableIn(const std::string& three_dir) {
  return !three_dir.empty() && std::ifstream(three_dir + "/three.min.js").good() &&
         std::ifstream(three_dir + "/examples/js/controls/OrbitControls.js").good();
}

bool ReplayPagesAvailable() { return ReplayPagesAvailableIn(kThreeDir); }

std::string ThreeLicenceComment(std::string_view licence_text) {
  if (licence_text.empty()) return "three.js: MIT licence, https://github.com/mrdoob/three.js/blob/dev/LICENSE";
  return CommentSafe(licence_text);
}

ReplayFrame FrameOfMonitor(const Monitor& m, std::uint64_t cycle) {
  ReplayFrame f;
  f.cycle = cycle;
  const Index& ix = m.index();
  for (int id = 0; id < ix.NumPrimitives(); ++id) f.shapes.push_back(m.ShapeOf(id));
  for (const auto& [cell, members] : ix.Leaves())
    if (!members.empty()) f.leaves.push_back(cell);
  return f;
}

ReplayRecorder::ReplayRecorder(const Monitor& m, double cycle_s) : m_(m) {
  page_.cycle_s = cycle_s;
  page_.names = m.PrimitiveNames();
  const Index& ix = m.index();
  for (int id = 0; id < ix.NumPrimitives(); ++id) {
    const double ext = ix.Shape(id).radius - m.ShapeOf(id).radius;
    page_.moving.push_back(ext > 0);
    page_.extension_m.push_back(ext);
  }
}

void ReplayRecorder::Record(const CycleReport& r) {
  const bool event = !r.events.empty();
  total_events_ += r.events.size();
  const bool first = page_.frames.empty();
  bool keep = first || (event && !cut_) || r.cycle % stride_ == 0;
  if (keep && page_.frames.size() >= kReplayMaxFrames) {
    keep = false;
    cut_ = cut_ || event;
  }
  for (const MonitorEvent& e : r.events) {
    if (!keep || page_.events.size() >= kReplayMaxEvents) break;
    ReplayEvent x;
    x.cycle = r.cycle;
    x.kind = ToString(e.kind);
    x.a = e.a;
    x.b = e.b;
    x.gap_m = e.distance_m;
    x.required_m = e.clearance_m;
    x.text = FormatEventText(m_, r.cycle, e);
    page_.events.push_back(std::move(x));
  }
  page_.cycles = r.cycle + 1;
  if (keep) {
    page_.frames.push_back(FrameOfMonitor(m_, r.cycle));
    has_event_.push_back(event);
    if (!event) ++quiet_frames_;
    if (quiet_frames_ > kReplayFramesWithoutEvents) Thin();
  }
}

void ReplayRecorder::Thin() {
  stride_ *= 2;
  std::size_t w = 0;
  quiet_frames_ = 0;
  for (std::size_t k = 0; k < page_.frames.size(); ++k) {
    const bool keep = k == 0 || has_event_[k] || page_.frames[k].cycle % stride_ == 0;
    if (!keep) continue;
    if (!has_event_[k]) ++quiet_frames_;
    page_.frames[w] = std::move(page_.frames[k]);
    has_event_[w] = has_event_[k];
    ++w;
  }
  page_.frames.resize(w);
  has_event_.resize(w);
}

ReplayPage ReplayRecorder::Finish(const std::string& title, const std::string& subtitle) {
  // The last cycle, kept or not: the monitor is still in its state.
  if (!page_.frames.empty() && page_.frames.back().cycle + 1 != page_.cycles)
    page_.frames.push_back(FrameOfMonitor(m_, page_.cycles - 1));
  page_.title = title;
  page_.subtitle = subtitle + " " + std::to_string(page_.frames.size()) + " of " + std::to_string(page_.cycles) +
                   " cycles shown (every cycle with an event" + (cut_ ? ", up to the frame limit" : "") + ", and one in " +
                   std::to_string(stride_) + " of the others); " + std::to_string(page_.events.size()) + " of the run's " +
                   std::to_string(total_events_) + " events, those of the cycles shown" +
                   (page_.events.size() >= kReplayMaxEvents ? ", up to the limit" : "") + ".";
  return page_;
}

std::string RenderReplayHtml(const ReplayPage& page) {
  // The data: the primitives, each kept frame's placements, the events.
  std::string d = "{\"title\":" + JsonQuote(page.title) + ",\"cycles\":" + std::to_string(page.cycles) + ",\"cycle_s\":";
  Num(&d, page.cycle_s > 0 ? page.cycle_s : 0.01);
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);  // no shape: zero, below
  for (const ReplayFrame& f : page.frames)
    for (const Primitive& p : f.shapes) {
      const Aabb b = BoundsOf(p);
      lo = lo.cwiseMin(b.lo);
      hi = hi.cwiseMax(b.hi);
    }
  if (page.frames.empty() || page.frames.front().shapes.empty()) lo = hi = Vec3::Zero();
  d += ",\"bounds\":[[";
  Vec(&d, lo);
  d += "],[";
  Vec(&d, hi);
  d += "]],\"primitives\":[";
  const std::vector<Primitive>* first = page.frames.empty() ? nullptr : &page.frames.front().shapes;
  for (std::size_t i = 0; i < page.names.size(); ++i) {
    const Primitive* p = first && i < first->size() ? &(*first)[i] : nullptr;
    d += i ? "," : "";
    d += "{\"name\":" + JsonQuote(page.names[i]) + ",\"kind\":\"";
    d += !p ? "sphere" : p->kind == CoreKind::kBox ? "box" : p->kind == CoreKind::kSegment ? "capsule" : "sphere";
    d += "\",\"radius\":";
    Num(&d, p ? p->radius : 0.0);
    d += ",\"half\":[";
    Vec(&d, p ? p->half : Vec3::Zero());
    d += "],\"moving\":";
    d += i < page.moving.size() && page.moving[i] ? "true" : "false";
    d += ",\"extension\":";
    Num(&d, i < page.extension_m.size() ? page.extension_m[i] : 0.0);
    d += '}';
  }
  d += "],\"frames\":[";
  for (std::size_t k = 0; k < page.frames.size(); ++k) {
    const ReplayFrame& f = page.frames[k];
    d += k ? ",{" : "{";
    d += "\"cycle\":" + std::to_string(f.cycle) + ",\"shapes\":[";
    for (std::size_t i = 0; i < page.names.size(); ++i) {
      d += i ? "," : "";
      const ReplayFrame& f0 = page.frames.front();
      const bool in_first = i < f0.shapes.size() && !(i < f0.hidden.size() && f0.hidden[i]);
      const bool still = k > 0 && in_first && i < page.moving.size() && !page.moving[i];  // a static: as in the first frame
      if (i >= f.shapes.size() || (i < f.hidden.size() && f.hidden[i])) d += "null";
      else if (still) d += "0";
      else Placement(&d, f.shapes[i]);
    }
    d += "],\"leaves\":[";
    for (std::size_t j = 0; j < f.leaves.size(); ++j) {
      d += j ? "," : "";
      CellJson(&d, f.leaves[j]);
    }
    d += "]}";
  }
  d += "],\"events\":[";
  for (std::size_t j = 0; j < page.events.size(); ++j) {
    const ReplayEvent& e = page.events[j];
    d += j ? ",{" : "{";
    d += "\"cycle\":" + std::to_string(e.cycle) + ",\"kind\":" + JsonQuote(e.kind) + ",\"a\":" + std::to_string(e.a) +
         ",\"b\":" + std::to_string(e.b) + ",\"gap\":";
    Num(&d, e.gap_m);
    d += ",\"required\":";
    Num(&d, e.required_m);
    d += ",\"text\":" + JsonQuote(e.text) + "}";
  }
  d += "],\"divergence\":";
  if (page.divergence) {
    const ReplayDivergence& v = *page.divergence;
    d += "{\"cycle\":" + std::to_string(v.cycle) + ",\"a\":" + std::to_string(v.a) + ",\"b\":" + std::to_string(v.b) +
         ",\"leaf\":";
    if (v.leaf) CellJson(&d, *v.leaf);
    else d += "null";
    d += ",\"what\":" + JsonQuote(v.what) + ",\"exact\":" + JsonQuote(v.exact_squared) + "}";
  } else {
    d += "null";
  }
  d += "}";

  const std::string dir(kThreeDir);
  const std::string three = ReadAll(dir + "/three.min.js"), orbit = ReadAll(dir + "/examples/js/controls/OrbitControls.js");
  const std::string licence = ThreeLicenceComment(ReadAll("/usr/share/doc/libjs-three/copyright"));

  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + XmlEscape(page.title) +
       "</title>\n<style>\nbody{margin:0;font:13px sans-serif;color:#222;overflow:hidden}\n"
       "#bar{height:60px;padding:6px 10px;box-sizing:border-box;border-bottom:1px solid #ccc}\n"
       "#bar h1{font-size:15px;margin:0 0 4px 0}#timeline{width:50%;vertical-align:middle}\n"
       "#main{display:flex}#side{width:320px;height:calc(100vh - 70px);overflow:auto;border-left:1px solid #ccc;"
       "padding:6px;box-sizing:border-box}\n#events{list-style:none;padding:0;margin:0;font-size:12px}"
       "#events li{cursor:pointer;padding:1px 2px}#events li:hover{background:#eef}\n"
       "#events li.imminent-collision{color:#b01010}.div{color:#c05000;font-weight:bold}"
       "#replay-state{display:none}#tip{position:fixed;display:none;background:#ffe;border:1px solid #998;"
       "padding:1px 4px;font-size:12px;pointer-events:none}\n</style></head><body>\n<div id=\"bar\"><h1>" +
       XmlEscape(page.title) + "</h1><span id=\"cycle\"></span> <button id=\"play\">play</button> speed "
       "<select id=\"speed\"><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option>"
       "<option>4</option></select> <input id=\"timeline\" type=\"range\" min=\"0\" value=\"0\"> <label><input id=\"leaves\" "
       "type=\"checkbox\"> octree leaves</label> <span class=\"keys\">keys: arrows step, space plays, 1 2 3 top front side, "
       "0 orbit, o leaves, b buffers</span></div>\n<div id=\"main\"><div id=\"view\"></div><div id=\"side\"><p>" +
       XmlEscape(page.subtitle) + "</p><h2 style=\"font-size:13px\">This cycle</h2><div id=\"now\"></div>"
       "<h2 style=\"font-size:13px\">Events (click to go)</h2><ul id=\"events\"></ul></div></div>\n"
       "<div id=\"tip\"></div><pre id=\"replay-state\"></pre>\n<script id=\"replay-data\" type=\"application/json\">" +
       ScriptSafe(d) + "</script>\n<script>/* three.js (Debian libjs-three), inlined with its licence:\n" + licence +
       "\n*/\n" + ScriptSafe(three) + "\n</script>\n<script>\n" + ScriptSafe(orbit) + "\n</script>\n<script>\n" +
       ScriptSafe(kReplayPageJs) + "\n</script>\n</body></html>\n";
  return h;
}

}  // namespace octoguard
