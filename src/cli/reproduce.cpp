// `octoguard reproduce CASE [--shrink OUT]`.
#include <cstdio>
#include <fstream>

#include "replay.h"
#include "shrink.h"
#include "commands.h"
#include "octoguard/io/picture.h"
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

}  // namespace

int RunReproduce(const std::string& case_path, const std::string& shrink_out, const std::string& picture) {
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
