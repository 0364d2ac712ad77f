// SVG pictures of a workspace: see include/octoguard/io/picture.h.
#include "octoguard/io/picture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "octoguard/core/monitor.h"
#include "octoguard/core/scene.h"

namespace octoguard {
namespace {

struct View {
  const char* id;
  const char* label;
  Vec3 u, v, w;  // screen right, screen up, towards the viewer
};

std::array<View, 4> Views() {
  const Vec3 w = Vec3(1, 1, 1).normalized();
  const Vec3 u = Vec3::UnitZ().cross(w).normalized();
  return {View{"top", "top (x right, y up)", Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()},
          View{"front", "front (x right, z up)", Vec3::UnitX(), Vec3::UnitZ(), -Vec3::UnitY()},
          View{"side", "side (y right, z up)", Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitX()},
          View{"oblique", "oblique (from +x +y +z)", u, w.cross(u), w}};
}

std::string F(double x) {
  char b[320];  // "%.6f" of -DBL_MAX is 317 characters: no double is cut short
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

std::string G(double x, const char* fmt = "%.4g") {
  char b[320];  // "%.6f" of -DBL_MAX is 317 characters: no double is cut short
  std::snprintf(b, sizeof b, fmt, x);
  return b;
}

constexpr double kPanel = 470, kGap = 20, kTop = 60;

struct Panel {
  View view;
  double x0 = 0, y0 = 0;  // top-left corner on the page
  double umin = 0, vmax = 0, scale = 1;
  double dx = 0, dy = 0;  // centres the view's extent in the panel
  [[nodiscard]] double X(const Vec3& p) const { return x0 + 10 + dx + (p.dot(view.u) - umin) * scale; }
  [[nodiscard]] double Y(const Vec3& p) const { return y0 + 10 + dy + (vmax - p.dot(view.v)) * scale; }
  [[nodiscard]] std::string P(const Vec3& p) const { return F(X(p)) + "," + F(Y(p)); }
};

std::array<Vec3, 8> Corners(const Vec3& c, const Mat3& R, const Vec3& h) {
  std::array<Vec3, 8> out;
  for (int k = 0; k < 8; ++k)
    out[k] = c + R * Vec3((k & 1 ? 1 : -1) * h.x(), (k & 2 ? 1 : -1) * h.y(), (k & 4 ? 1 : -1) * h.z());
  return out;
}

// Convex hull of projected points (Andrew's monotone chain), as "x,y x,y ...".
std::string Hull(const Panel& pn, const std::array<Vec3, 8>& pts) {
  std::vector<std::pair<double, double>> p;
  for (const Vec3& q : pts) p.emplace_back(pn.X(q), pn.Y(q));
  std::sort(p.begin(), p.end());
  const auto cross = [](auto o, auto a, auto b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);  // the chain's last point is its first; k >= 2, the lower chain's first two points
  std::string s;
  for (const auto& [x, y] : h) s += (s.empty() ? "" : " ") + F(x) + "," + F(y);
  return s;
}

const char* Fill(PictureShape::Role r) {
  switch (r) {
    case PictureShape::Role::kStatic: return "#9aa5b1";
    case PictureShape::Role::kMoving: return "#3b82f6";
    case PictureShape::Role::kHighlight: return "#dc2626";
    case PictureShape::Role::kLeaf: return "#f59e0b";
  }
  return "#000";
}

const char* RoleClass(PictureShape::Role r) {
  switch (r) {
    case PictureShape::Role::kStatic: return "static";
    case PictureShape::Role::kMoving: return "moving";
    case PictureShape::Role::kHighlight: return "highlight";
    case PictureShape::Role::kLeaf: return "leaf";
  }
  return "";
}

std::string Shape(const Panel& pn, const PictureShape& s) {
  const Primitive& p = s.shape;
  const std::string col = Fill(s.role);
  const double r = p.radius * pn.scale;
  std::string head = "<g class=\"primitive " + std::string(RoleClass(s.role)) + "\" data-name=\"" + XmlEscape(s.name) +
                     "\"><title>" + XmlEscape(s.name) + " (" + ToString(p.kind) + ")</title>";
  std::string body;
  if (s.role == PictureShape::Role::kLeaf)
    return head + "<polygon points=\"" + Hull(pn, Corners(p.a, p.R, p.half)) + "\" fill=\"" + col +
           "\" fill-opacity=\"0.08\" stroke=\"" + col + "\" stroke-width=\"1.5\" stroke-dasharray=\"4 2\"/></g>\n";
  // Points and thin shapes stay visible: at least 0.75 px, 3 px when highlighted.
  const double min_r = s.role == PictureShape::Role::kHighlight ? 4.0 : 0.75;
  if (s.role == PictureShape::Role::kHighlight && s.extension_m > 0) {
    // The extended shape (radius + buffer) as a halo: the same projection, wider.
    const std::string w = F(2 * (p.radius + s.extension_m) * pn.scale);
    const std::string halo = "\" stroke=\"" + col + "\" stroke-opacity=\"0.18\" stroke-width=\"" + w +
                             "\" stroke-linecap=\"round\" stroke-linejoin=\"round\" fill=\"none\" class=\"extended\"/>";
    if (p.kind == CoreKind::kBox)
      body += "<polygon points=\"" + Hull(pn, Corners(p.a, p.R, p.half)) + halo;
    else
      body += "<line x1=\"" + F(pn.X(p.a)) + "\" y1=\"" + F(pn.Y(p.a)) + "\" x2=\"" + F(pn.X(p.b) + 1e-3) + "\" y2=\"" +
              F(pn.Y(p.b)) + halo;
  }
  switch (p.kind) {
    case CoreKind::kPoint:
      body += "<circle cx=\"" + F(pn.X(p.a)) + "\" cy=\"" + F(pn.Y(p.a)) + "\" r=\"" + F(std::max(r, min_r)) + "\" fill=\"" + col +
             "\" fill-opacity=\"0.55\" stroke=\"" + col + "\" stroke-width=\"0.8\"/>";
      break;
    case CoreKind::kSegment:
      // The projection of a capsule is the projected segment swept by its radius.
      body += "<line x1=\"" + F(pn.X(p.a)) + "\" y1=\"" + F(pn.Y(p.a)) + "\" x2=\"" + F(pn.X(p.b)) + "\" y2=\"" +
             F(pn.Y(p.b)) + "\" stroke=\"" + col + "\" stroke-opacity=\"0.55\" stroke-linecap=\"round\" stroke-width=\"" +
             F(std::max(2 * r, 2 * min_r)) + "\"/>";
      break;
    case CoreKind::kBox:
      // The projection of a rounded box: the hull of its corners swept by its radius.
      body += "<polygon points=\"" + Hull(pn, Corners(p.a, p.R, p.half)) + "\" fill=\"" + col + "\" fill-opacity=\"0.55\" stroke=\"" +
             col + "\" stroke-opacity=\"" + (2 * r >= 1 ? "0.55" : "0.9") + "\" stroke-linejoin=\"round\" stroke-width=\"" +
             F(std::max(2 * r, 0.8)) + "\"/>";
      break;
  }
  return head + body + "</g>\n";
}

// The closest points of the two shapes' surfaces (of their cores when they touch or overlap).
std::pair<Vec3, Vec3> Witness(const Primitive& a, const Primitive& b) {
  const DistanceResult d = CoreDistance(a, b);
  Vec3 pa = d.p_WA, pb = d.p_WB;
  const Vec3 dir = pb - pa;
  const double n = dir.norm();
  if (n > a.radius + b.radius) {
    pa += dir * (a.radius / n);
    pb -= dir * (b.radius / n);
  }
  return {pa, pb};
}

double NiceLength(double max_m) {
  double best = 0.001;
  for (double e = 1e-3; e <= 1e3; e *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * e <= max_m) best = m * e;
  return best;
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters even escaped: shown as '?'.
        o += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? '?' : c;
    }
  }
  return o;
}

std::string RenderSvg(const Picture& pic) {
  const std::array<View, 4> views = Views();
  // One scale for the four views (the scale bar holds for all): the largest
  // that fits every shape's bounds in every view.
  Aabb world;
  bool any = false;
  const auto grow = [&](const Aabb& b) {
    world.lo = any ? world.lo.cwiseMin(b.lo) : b.lo;
    world.hi = any ? world.hi.cwiseMax(b.hi) : b.hi;
    any = true;
  };
  for (const PictureShape& s : pic.shapes) grow(BoundsOf(s.shape));  // cells are clipped to these bounds
  for (const auto& [p, q] : pic.skeleton) grow({p.cwiseMin(q), p.cwiseMax(q)});
  if (!any) world = {Vec3::Constant(-1), Vec3::Constant(1)};
  const Vec3 pad = Vec3::Constant(0.05 * std::max(0.1, (world.hi - world.lo).maxCoeff()));
  world.lo -= pad;
  world.hi += pad;
  const Vec3 centre = (world.lo + world.hi) / 2, half = (world.hi - world.lo) / 2;
  const std::array<Vec3, 8> box = Corners(centre, Mat3::Identity(), half);
  std::array<Panel, 4> panels;
  double scale = INFINITY;
  for (int k = 0; k < 4; ++k) {
    Panel& pn = panels[k];
    pn.view = views[k];
    pn.x0 = kGap + (k % 2) * (kPanel + kGap);
    pn.y0 = kTop + (k / 2) * (kPanel + kGap + 20);
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    for (const Vec3& c : box) {
      umin = std::min(umin, c.dot(pn.view.u));
      umax = std::max(umax, c.dot(pn.view.u));
      vmin = std::min(vmin, c.dot(pn.view.v));
      vmax = std::max(vmax, c.dot(pn.view.v));
    }
    pn.umin = umin;
    pn.vmax = vmax;
    pn.dx = umax - umin;  // the extents, until the scale is known
    pn.dy = vmax - vmin;
    scale = std::min(scale, (kPanel - 20) / std::max({umax - umin, vmax - vmin, 1e-9}));
  }
  for (Panel& pn : panels) {
    pn.dx = ((kPanel - 20) - pn.dx * scale) / 2;
    pn.dy = ((kPanel - 20) - pn.dy * scale) / 2;
  }
  const double width = 2 * kPanel + 3 * kGap;
  const double legend_y = kTop + 2 * (kPanel + kGap + 20);
  const double height = legend_y + 70 + 18.0 * static_cast<double>(pic.pairs.size());
  std::string o = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + F(width) + "\" height=\"" + F(height) + "\" viewBox=\"0 0 " +
       F(width) + " " + F(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o += "<text x=\"" + F(kGap) + "\" y=\"24\" font-size=\"18\" font-weight=\"bold\">" + XmlEscape(pic.title) + "</text>\n";
  o += "<text x=\"" + F(kGap) + "\" y=\"44\" fill=\"#444\">" + XmlEscape(pic.subtitle) + "</text>\n";
  for (int k = 0; k < 4; ++k) {
    Panel& pn = panels[k];
    pn.scale = scale;
    o += "<g class=\"view\" id=\"view-" + std::string(pn.view.id) + "\">\n";
    o += "<clipPath id=\"clip-" + std::string(pn.view.id) + "\"><rect x=\"" + F(pn.x0) + "\" y=\"" + F(pn.y0) + "\" width=\"" +
         F(kPanel) + "\" height=\"" + F(kPanel) + "\"/></clipPath>\n";
    o += "<rect x=\"" + F(pn.x0) + "\" y=\"" + F(pn.y0) + "\" width=\"" + F(kPanel) + "\" height=\"" + F(kPanel) +
         "\" fill=\"#fafafa\" stroke=\"#ccc\"/>\n";
    o += "<text x=\"" + F(pn.x0) + "\" y=\"" + F(pn.y0 + kPanel + 15) + "\" fill=\"#444\">" + pn.view.label + "</text>\n";
    o += "<g clip-path=\"url(#clip-" + std::string(pn.view.id) + ")\">\n";
    for (const Cell& c : pic.cells)
      o += "<polygon class=\"cell\" points=\"" + Hull(pn, Corners(c.lo + Vec3::Constant(c.edge / 2), Mat3::Identity(),
                                                                    Vec3::Constant(c.edge / 2))) +
           "\" fill=\"none\" stroke=\"#bbb\" stroke-width=\"0.5\"/>\n";
    // Far shapes first (painter's order along the view direction, by twice each midpoint's depth: no rounding).
    std::vector<int> order(pic.shapes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    // Leaves and static shapes under the moving ones, the pair shown on top.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      const auto layer = [&](int i) {
        switch (pic.shapes[i].role) {
          case PictureShape::Role::kLeaf: return 0;
          case PictureShape::Role::kStatic: return 1;
          case PictureShape::Role::kMoving: return 2;
          case PictureShape::Role::kHighlight: return 3;
        }
        return 0;
      };
      const auto depth = [&](int i) { return (pic.shapes[i].shape.a + pic.shapes[i].shape.b).dot(pn.view.w); };
      return std::make_pair(layer(a), depth(a)) < std::make_pair(layer(b), depth(b));
    });
    for (const auto& [p, q] : pic.skeleton)
      o += "<line class=\"skeleton\" x1=\"" + F(pn.X(p)) + "\" y1=\"" + F(pn.Y(p)) + "\" x2=\"" + F(pn.X(q)) + "\" y2=\"" +
           F(pn.Y(q)) + "\" stroke=\"#333\" stroke-width=\"1\" stroke-linecap=\"round\"/>\n";
    for (int i : order) o += Shape(pn, pic.shapes[i]);
    for (const Cell& c : pic.marked_cells)
      o += "<polygon class=\"marked-cell\" points=\"" +
           Hull(pn, Corners(c.lo + Vec3::Constant(c.edge / 2), Mat3::Identity(), Vec3::Constant(c.edge / 2))) +
           "\" fill=\"none\" stroke=\"#f59e0b\" stroke-width=\"1.5\" stroke-dasharray=\"4 2\"/>\n";
    for (std::size_t pi = 0; pi < pic.pairs.size(); ++pi) {
      const PicturePair& pp = pic.pairs[pi];
      if (pp.a < 0 || pp.b < 0) continue;
      const auto [wa, wb] = Witness(pic.shapes[pp.a].shape, pic.shapes[pp.b].shape);
      const double lift = 5 + 14 * static_cast<double>(pi);  // labels of several pairs stacked
      o += "<g class=\"pair\"><line x1=\"" + F(pn.X(wa)) + "\" y1=\"" + F(pn.Y(wa)) + "\" x2=\"" + F(pn.X(wb)) + "\" y2=\"" +
           F(pn.Y(wb)) + "\" stroke=\"#111\" stroke-width=\"1.2\" stroke-dasharray=\"3 2\"/>";
      for (const Vec3& w : {wa, wb}) o += "<circle cx=\"" + F(pn.X(w)) + "\" cy=\"" + F(pn.Y(w)) + "\" r=\"1.5\" fill=\"#111\"/>";
      o += "<text x=\"" + F((pn.X(wa) + pn.X(wb)) / 2 + 5) + "\" y=\"" + F((pn.Y(wa) + pn.Y(wb)) / 2 - lift) + "\">gap " +
           G(pp.distance_m) + " m</text></g>\n";
    }
    o += "</g>\n</g>\n";
  }
  // Legend and scale bar.
  o += "<g id=\"legend\">\n";
  double x = kGap;
  const auto item = [&](const char* colour, const std::string& text) {
    o += "<rect x=\"" + F(x) + "\" y=\"" + F(legend_y) + "\" width=\"14\" height=\"14\" fill=\"" + colour +
         "\" fill-opacity=\"0.55\"/><text x=\"" + F(x + 20) + "\" y=\"" + F(legend_y + 12) + "\">" + text + "</text>\n";
    x += 40 + 6.5 * static_cast<double>(text.size());
  };
  item(Fill(PictureShape::Role::kMoving), "moving");
  item(Fill(PictureShape::Role::kStatic), "static");
  item(Fill(PictureShape::Role::kHighlight), "pair shown (halo: its safety buffer)");
  if (!pic.skeleton.empty()) item("#333333", "joint to joint");
  if (!pic.cells.empty()) item("#bbbbbb", "octree leaf");
  if (!pic.marked_cells.empty()) item("#f59e0b", "leaf of the pair");
  double y = legend_y + 34;
  for (const PicturePair& pp : pic.pairs) {
    if (pp.a < 0 || pp.b < 0) continue;
    o += "<text x=\"" + F(kGap) + "\" y=\"" + F(y) + "\">" + XmlEscape(pic.shapes[pp.a].name) + " &#8596; " +
         XmlEscape(pic.shapes[pp.b].name) + ": gap " + G(pp.distance_m, "%.6f") + " m, required clearance " +
         G(pp.clearance_m, "%.6f") + " m" + (pp.note.empty() ? "" : "; " + XmlEscape(pp.note)) + "</text>\n";
    y += 18;
  }
  o += "</g>\n";
  const double bar_m = NiceLength(150 / scale);
  const double bx = width - kGap - bar_m * scale, by = legend_y + 8;
  o += "<g id=\"scale-bar\"><line x1=\"" + F(bx) + "\" y1=\"" + F(by) + "\" x2=\"" + F(bx + bar_m * scale) + "\" y2=\"" + F(by) +
       "\" stroke=\"#111\" stroke-width=\"3\"/><text x=\"" + F(bx + bar_m * scale) + "\" y=\"" + F(by + 18) + "\" text-anchor=\"end\">" + G(bar_m, "%g") +
       " m (every view)</text></g>\n";
  o += "</svg>\n";
  return o;
}

Picture PictureOfMonitor(const Monitor& m, const Scene& scene, const CycleReport* report, bool octree, int pair_a, int pair_b) {
  Picture pic;
  for (std::size_t r = 0; r < scene.robots.size(); ++r) {
    const RobotSpec& rb = scene.robots[r];
    for (std::size_t j = 0; j < rb.joints.size(); ++j)
      pic.skeleton.emplace_back(m.LinkPose(static_cast<int>(r), ParentLink(rb, j)).translation(),
                                m.LinkPose(static_cast<int>(r), static_cast<int>(j + 1)).translation());
  }
  const Index& ix = m.index();
  std::vector<std::pair<int, int>> pairs;
  if (pair_a >= 0 && pair_b >= 0) {
    pairs.emplace_back(std::min(pair_a, pair_b), std::max(pair_a, pair_b));
  } else if (report) {
    for (const MonitorEvent& e : report->events)
      if (e.kind == MonitorEventKind::kImminentCollision) pairs.emplace_back(e.a, e.b);
  }
  for (int id = 0; id < ix.NumPrimitives(); ++id) {
    PictureShape s;
    s.name = m.PrimitiveName(id);
    s.shape = m.ShapeOf(id);
    const bool moving = ix.Shape(id).radius > s.shape.radius;
    s.role = moving ? PictureShape::Role::kMoving : PictureShape::Role::kStatic;
    s.extension_m = ix.Shape(id).radius - s.shape.radius;
    for (const auto& [a, b] : pairs)
      if (a == id || b == id) s.role = PictureShape::Role::kHighlight;
    pic.shapes.push_back(s);
  }
  for (const auto& [a, b] : pairs) {
    PicturePair pp;
    pp.a = a;
    pp.b = b;
    pp.distance_m = Distance(pic.shapes[a].shape, pic.shapes[b].shape);
    pp.clearance_m = (ix.Shape(a).radius - pic.shapes[a].shape.radius) + (ix.Shape(b).radius - pic.shapes[b].shape.radius);
    pic.pairs.push_back(pp);
    for (const int id : {a, b})
      for (const Cell& c : ix.LocationsOf(id)) pic.marked_cells.push_back(c);
  }
  if (octree)
    for (const auto& [cell, members] : ix.Leaves())
      if (!members.empty()) pic.cells.push_back(cell);
  return pic;
}

}  // namespace octoguard
