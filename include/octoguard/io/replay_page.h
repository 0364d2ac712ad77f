// The interactive replay page (docs/formats.md, "Replay pages"): one
// self-contained HTML file with three.js inlined (Debian's libjs-three, its
// licence kept), a trace or a counterexample's cycles drawn to scale in 3D,
// with a timeline, play and pause, keyboard steps, orthographic views, the
// octree's leaves and an events list. Written by `octoguard view`,
// `octoguard run --view` and `octoguard reproduce --view`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/core/geometry.h"

namespace octoguard {

class Monitor;
struct CycleReport;

struct ReplayEvent {
  std::uint64_t cycle = 0;
  std::string kind;          ///< "imminent-collision", "speed-bound", ...
  int a = -1, b = -1;        ///< primitive indices (-1: none)
  double gap_m = 0.0, required_m = 0.0;
  std::string text;          ///< the event's line, as `octoguard run` prints it
};

struct ReplayFrame {
  std::uint64_t cycle = 0;
  std::vector<Primitive> shapes;  ///< every primitive, unextended, world frame
  std::vector<Cell> leaves;       ///< the octree's leaves that hold a primitive
  std::vector<bool> hidden;       ///< per primitive: removed (a case's operations); empty: none
};

/// A case's first divergence, marked on its cycle.
struct ReplayDivergence {
  std::uint64_t cycle = 0;
  int a = -1, b = -1;
  std::optional<Cell> leaf;  ///< the leaf that lacks `a`
  std::string what;          ///< the divergence as `octoguard reproduce` prints it
  std::string exact_squared; ///< the exact squared distance, "num/den"
};

struct ReplayPage {
  std::string title, subtitle;
  std::vector<std::string> names;  ///< per primitive
  std::vector<bool> moving;
  std::vector<double> extension_m; ///< per primitive: its buffer (drawn faintly around moving ones)
  std::vector<ReplayFrame> frames; ///< the cycles kept (see KeepCycle)
  std::vector<ReplayEvent> events; ///< every event, kept cycles or not
  std::optional<ReplayDivergence> divergence;
  std::uint64_t cycles = 0;        ///< cycles in the run, kept or not
  double cycle_s = 0.01;           ///< the scene's cycle, for playing at real time
};

/// The page's subsampling rule: a cycle is kept when it has an event, or is
/// the first or last, or falls on the stride that keeps at most
/// kReplayFramesWithoutEvents of the others; at most kReplayMaxFrames in all.
/// The page holds the events of the cycles kept, at most kReplayMaxEvents.
inline constexpr std::uint64_t kReplayFramesWithoutEvents = 4000;
inline constexpr std::size_t kReplayMaxFrames = 10000;
inline constexpr std::size_t kReplayMaxEvents = 40000;
/// The stride for a run of `cycles` cycles.
std::uint64_t ReplayStride(std::uint64_t cycles);

/// Whether the page can be written (this build has three.js to inline).
bool ReplayPagesAvailable();
/// Whether `three_dir` holds the two three.js files a page inlines
/// (three.min.js and examples/js/controls/OrbitControls.js); false for "".
bool ReplayPagesAvailableIn(const std::string& three_dir);

/// The monitor's world after a cycle as a frame (every primitive's shape and
/// the leaves that hold one).
ReplayFrame FrameOfMonitor(const Monitor& m, std::uint64_t cycle);

/// The text of the comment that carries three.js's licence into a page:
/// `licence_text` (the installed Debian copyright file, as the page reads
/// it) made comment-safe (CommentSafe, report.h), or a line naming the MIT
/// licence and where it is published when the text is empty.
std::string ThreeLicenceComment(std::string_view licence_text);

/// The HTML document; every number with 5 decimals.
std::string RenderReplayHtml(const ReplayPage& page);

/// Records a monitor's run cycle by cycle as a page, with the subsampling
/// rule: every cycle with an event is kept (up to kReplayMaxFrames), the
/// first and the last cycle, and of the others those on a stride that
/// doubles whenever more than kReplayFramesWithoutEvents of them are kept.
class ReplayRecorder {
 public:
  ReplayRecorder(const Monitor& m, double cycle_s);
  /// After each Monitor::Step, with its report.
  void Record(const CycleReport& r);
  /// The page; `title` and `subtitle` head it. Called with the monitor still
  /// in the state of its last cycle (that cycle is always shown).
  ReplayPage Finish(const std::string& title, const std::string& subtitle);

 private:
  void Thin();
  const Monitor& m_;
  ReplayPage page_;
  std::uint64_t stride_ = 1;
  std::size_t quiet_frames_ = 0;  // kept frames without an event
  std::vector<bool> has_event_;   // per kept frame
  bool cut_ = false;
  std::size_t total_events_ = 0;
};

}  // namespace octoguard
