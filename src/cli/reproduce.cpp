// `octoguard reproduce CASE [--shrink OUT]`.
#include <cstdio>
#include <fstream>

#include "replay.h"
#include "shrink.h"
#include "commands.h"
#include "octoguard/io/picture.h"
#include "octoguard/io/replay_page.h"
#include "octoguard/io/scene_file.h"

namespace octoguard::cli {
namespace {

void Sizes(const char* label, const oracle::Case& c) {
  std::printf("%s: %zu primitives, %zu cycles, %zu moves", label, c.prims.size(), c.steps.size(), c.NumMoves());
  if (c.NumOps() > 0) std::printf(", %zu operations", c.NumOps());
  std::printf("\n");
}

// The counterexample at its divergence: the primitive(s) involved, the
// leaves that hold them (and the leaf that lacks one), the exact distance.
bool WritePicture(const oracle::Divergence& d, const std::string& case_path, const std::string& out) {
  Picture pic;
  pic.title = "counterexample " + case_path + ": divergence at cycle " + std::to_string(d.cycle);
  pic.subtitle = d.what.size() > 160 ? d.what.substr(0, 157) + "..." : d.what;
  for (std::size_t i = 0; i < d.shapes.size(); ++i) {
    PictureShape s;
    s.name = "primitive " + std::to_string(i);
    s.shape = d.shapes[i];
    s.extension_m = i < d.extension_m.size() ? d.extension_m[i] : 0.0;
    s.role = static_cast<int>(i) == d.a || static_cast<int>(i) == d.b ? PictureShape::Role::kHighlight
             : d.moving[i]                                              ? PictureShape::Role::kMoving
                                                                        : PictureShape::Role::kStatic;
    pic.shapes.push_back(s);
  }
  pic.marked_cells = d.cells;
  if (d.leaf) pic.marked_cells.push_back(*d.leaf);
  if (d.a >= 0 && d.b >= 0) {
    PicturePair pp;
    pp.a = d.a;
    pp.b = d.b;
    pp.distance_m = Distance(d.shapes[d.a], d.shapes[d.b]);
    pp.clearance_m = d.extension_m[d.a] + d.extension_m[d.b];
    pp.note = "exact squared core distance " + d.exact_squared + " m^2";
    pic.pairs.push_back(pp);
  } else if (d.a >= 0 && d.leaf) {
    // The primitive and the leaf it meets but is not in: drawn as a pair with the leaf as a box.
    PictureShape leaf;
    leaf.name = "the leaf that lacks primitive " + std::to_string(d.a);
    leaf.shape = CellAsBox(*d.leaf);
    leaf.role = PictureShape::Role::kLeaf;
    pic.shapes.push_back(leaf);
    PicturePair pp;
    pp.a = d.a;
    pp.b = static_cast<int>(pic.shapes.size()) - 1;
    pp.distance_m = Distance(d.shapes[d.a], leaf.shape);
    pp.clearance_m = d.extension_m[d.a];
    pp.note = "exact squared core-to-leaf distance " + d.exact_squared + " m^2";
    pic.pairs.push_back(pp);
  }
  return WriteWhole(out, RenderSvg(pic));
}

// The case's cycles as a replay page, up to its divergence (or its end),
// the divergence marked: its primitives, the leaf that lacks one, the exact
// distance. The shapes are the case's own (unextended); the leaves are known
// at the divergence.
bool WriteView(const oracle::Case& c, const oracle::Divergence* d, const std::string& case_path, const std::string& out) {
  ReplayPage page;
  std::vector<Primitive> cur;
  std::vector<bool> gone;
  for (const auto& [p, mv] : c.prims) {
    cur.push_back(p);
    gone.push_back(false);
    page.moving.push_back(mv);
    page.extension_m.push_back(mv ? c.config.buffer_m : 0.0);
  }
  const std::size_t end = d && d->cycle >= 0 ? std::min<std::size_t>(static_cast<std::size_t>(d->cycle) + 1, c.steps.size())
                                             : c.steps.size();
  for (std::size_t t = 0; t < end && page.frames.size() < kReplayMaxFrames; ++t) {
    if (t < c.ops.size())
      for (const oracle::CaseOp& op : c.ops[t]) {
        if (op.kind == oracle::CaseOp::Kind::kAdd) {
          cur.push_back(op.shape);
          gone.push_back(false);
          page.moving.push_back(op.moving);
          page.extension_m.push_back(op.moving ? c.config.buffer_m : 0.0);
        } else if (op.kind == oracle::CaseOp::Kind::kRemove && op.a >= 0 && op.a < static_cast<int>(cur.size())) {
          gone[static_cast<std::size_t>(op.a)] = true;
        }
      }
    for (const Move& m : c.steps[t])
      if (m.id >= 0 && m.id < static_cast<int>(cur.size())) cur[static_cast<std::size_t>(m.id)] = m.shape;
    ReplayFrame f;
    f.cycle = t;
    f.shapes = cur;
    f.hidden = gone;
    if (d && static_cast<std::size_t>(d->cycle) == t) f.leaves = d->cells;
    page.frames.push_back(std::move(f));
  }
  for (std::size_t i = 0; i < cur.size(); ++i) page.names.push_back("primitive " + std::to_string(i));
  page.cycles = c.steps.size();
  page.title = "counterexample " + case_path + " (property " + c.property + ")";
  page.subtitle = "The case's cycles replayed up to " + std::string(d ? "its first divergence" : "its end") + ".";
  if (d) {
    ReplayDivergence v;
    v.cycle = static_cast<std::uint64_t>(std::max(d->cycle, 0));
    v.a = d->a;
    v.b = d->b;
    v.leaf = d->leaf;
    v.what = d->what;
    v.exact_squared = d->exact_squared;
    page.divergence = v;
    ReplayEvent e;
    e.cycle = v.cycle;
    e.kind = "divergence";
    e.a = d->a;
    e.b = d->b;
    e.text = "cycle " + std::to_string(v.cycle) + "  first divergence: " + d->what;
    page.events.push_back(e);
  }
  return WriteWhole(out, RenderReplayHtml(page));
}

}  // namespace

int RunReproduce(const std::string& case_path, const std::string& shrink_out, const std::string& picture,
                 const std::string& view) {
  auto text = ReadFile(case_path);
  if (!text) {
    std::fprintf(stderr, "octoguard: %s\n", text.error().message.c_str());
    return 2;
  }
  auto c = oracle::ParseCase(text.value(), case_path);
  if (!c) {
    std::fprintf(stderr, "octoguard: %s\n", c.error().message.c_str());
    return 2;
  }
  std::printf("case %s: property %s, seed %llu, index %s, N %d, min edge %g m, buffer %g m, guard %s\n",
              case_path.c_str(), c.value().property.c_str(), static_cast<unsigned long long>(c.value().seed),
              ToString(c.value().config.strategy), c.value().config.split_threshold, c.value().config.min_edge_m,
              c.value().config.buffer_m, c.value().config.speed_guard ? "on" : "off");
  Sizes("size", c.value());
  const auto d = oracle::Replay(c.value());
  if (!view.empty()) {
    if (!ReplayPagesAvailable()) {
      std::fprintf(stderr, "octoguard: --view: this build has no three.js to inline (Debian's libjs-three: run scripts/setup.sh)\n");
      return 2;
    }
    if (!WriteView(c.value(), d ? &*d : nullptr, case_path, view)) {
      std::fprintf(stderr, "octoguard: %s: cannot write the replay page\n", view.c_str());
      return 2;
    }
    std::printf("replay page written to %s\n", view.c_str());
  }
  if (!d) {
    std::printf(c.value().property == "X1" ? "agree: the index and the reference agree at every cycle\n"
                                           : "agree: the core and the exact oracle agree at every cycle\n");
    if (!shrink_out.empty()) std::printf("nothing to shrink\n");
    return 0;
  }
  std::printf("first divergence at cycle %d: %s\n", d->cycle, d->what.c_str());
  if (!picture.empty()) {
    if (!WritePicture(*d, case_path, picture)) {
      std::fprintf(stderr, "octoguard: %s: cannot write the picture\n", picture.c_str());
      return 2;
    }
    std::printf("picture of the divergence written to %s\n", picture.c_str());
  }
  if (!shrink_out.empty()) {
    int rounds = 0;
    const oracle::Case small = oracle::Shrink(c.value(), &rounds);
    std::ofstream(shrink_out) << oracle::WriteCase(small);
    std::printf("shrunk in %d accepted reductions\n", rounds);
    Sizes("shrunk size", small);
    const auto ds = oracle::Replay(small);
    std::printf("shrunk case diverges at cycle %d: %s\n", ds ? ds->cycle : -1, ds ? ds->what.c_str() : "(none)");
    std::printf("written to %s\n", shrink_out.c_str());
  }
  return 1;
}

}  // namespace octoguard::cli
