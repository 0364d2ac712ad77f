// Joint-angle trace files (CSV, like the paper's joint-angle files; see
// docs/formats.md): a header naming each column, then one row per cycle.
// TraceReader streams a file row by row in constant memory; ParseTrace and
// LoadTrace read a whole trace into memory (tests, short traces).
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "octoguard/core/result.h"

namespace octoguard {

/// The longest line a trace or waypoint file may hold (docs/formats.md, "Limits").
inline constexpr std::size_t kMaxCsvLineBytes = 1 << 20;

/// One row of a trace.
struct TraceRow {
  std::vector<double> joints;                  ///< in the monitor's joint order
  std::vector<std::array<double, 6>> poses;    ///< per object of TraceReader::object_ids(): x, y, z, roll, pitch, yaw
  double time_s = 0.0;                         ///< the time stamp, if the trace has a time_s column
  int line = 0;                                ///< file line
};

/// Reads a trace row by row. Every error names the file and line.
class TraceReader {
 public:
  /// Opens the file and reads its header, for a monitor whose joints are
  /// named `joint_names` (e.g. "left/j3") and whose movable objects are named
  /// `movable_objects` (with their scene object index).
  static Result<TraceReader> Open(const std::string& path, const std::vector<std::string>& joint_names,
                                  const std::vector<std::pair<std::string, int>>& movable_objects);
  /// The same over text in memory (kept alive by the caller).
  static Result<TraceReader> FromText(std::string_view text, const std::string& source,
                                      const std::vector<std::string>& joint_names,
                                      const std::vector<std::pair<std::string, int>>& movable_objects);
  TraceReader(TraceReader&&) noexcept;
  TraceReader& operator=(TraceReader&&) noexcept;
  ~TraceReader();

  /// The next row into `row` (its vectors are reused: no allocation per row
  /// once sized): true, or false at the end of the file, or a located error.
  Result<bool> Next(TraceRow* row);

  [[nodiscard]] bool has_time() const;
  /// Scene object indices of the objects whose pose the trace gives.
  [[nodiscard]] const std::vector<int>& object_ids() const;
  [[nodiscard]] const std::string& source() const;
  /// Rows read so far.
  [[nodiscard]] std::size_t rows() const;

 private:
  struct Impl;
  explicit TraceReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A whole trace in memory.
struct Trace {
  std::string source;
  bool has_time = false;
  /// Per row: the joint positions in the monitor's joint order.
  std::vector<std::vector<double>> joints;
  /// Per row: the time stamp (s), if the trace has a time_s column.
  std::vector<double> time_s;
  /// Movable objects whose pose the trace gives: their index in `objects`
  /// of the scene, and per row their pose (x, y, z, roll, pitch, yaw).
  std::vector<int> object_ids;
  std::vector<std::vector<std::array<double, 6>>> object_poses;  // [row][k]
  std::vector<int> line;  ///< file line of each row
  [[nodiscard]] std::size_t rows() const { return joints.size(); }
};

/// Parses a whole trace (see TraceReader). Every joint must have a column.
Result<Trace> ParseTrace(std::string_view text, const std::string& source, const std::vector<std::string>& joint_names,
                         const std::vector<std::pair<std::string, int>>& movable_objects);
Result<Trace> LoadTrace(const std::string& path, const std::vector<std::string>& joint_names,
                        const std::vector<std::pair<std::string, int>>& movable_objects);

/// Splits a CSV line into fields, trimming spaces, tabs and a trailing CR.
void SplitCsv(std::string_view line, std::vector<std::string_view>* out);

/// Reads lines of at most kMaxCsvLineBytes from a file or from text; the
/// line buffer is reused. A UTF-8 byte-order mark at the start is skipped.
class LineSource {
 public:
  static Result<LineSource> OpenFile(const std::string& path);
  static LineSource OfText(std::string_view text, const std::string& source = "");
  LineSource(LineSource&& o) noexcept;
  LineSource& operator=(LineSource&& o) noexcept;
  ~LineSource();
  /// The next line without its newline: true, false at the end, or an error
  /// ("line L is longer than 1 MiB", a read error).
  Result<bool> Next(std::string_view* line);
  [[nodiscard]] int line_no() const { return line_no_; }

 private:
  LineSource() = default;
  std::FILE* f_ = nullptr;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::string buf_;
  std::vector<char> chunk_;  ///< file reads, 64 KiB at a time
  std::size_t chunk_pos_ = 0, chunk_len_ = 0;
  int line_no_ = 0;
  bool first_ = true;
  std::string path_;
};

}  // namespace octoguard
