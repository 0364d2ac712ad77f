// The trace reader: see include/octoguard/trace.h and docs/formats.md.
#include "octoguard/trace.h"

#include <charconv>
#include <cmath>
#include <map>

#include "octoguard/scene.h"

namespace octoguard {
namespace {

std::vector<std::string_view> SplitCsv(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      std::string_view f = line.substr(start, i - start);
      while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
      while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
      out.push_back(f);
      start = i + 1;
    }
  }
  return out;
}

constexpr const char* kPoseFields[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};

}  // namespace

Result<Trace> ParseTrace(std::string_view text, const std::string& source, const std::vector<std::string>& joint_names,
                         const std::vector<std::pair<std::string, int>>& movable_objects) {
  Trace t;
  t.source = source;
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  std::size_t li = 0;
  while (li < lines.size() && (lines[li].empty() || lines[li][0] == '#' || lines[li] == "\r")) ++li;
  if (li == lines.size()) return Error{source + ": empty trace: expected a header line naming the columns"};
  const int header_line = static_cast<int>(li) + 1;
  const auto header = SplitCsv(lines[li]);
  const auto where = [&](int line) { return source + ":" + std::to_string(line) + ": "; };

  // Column roles: -1 time, >= 0 joint index, -2 - k object pose field k of object slot.
  std::vector<int> role(header.size(), 0);
  std::map<std::string, int> joint_of, object_of;
  for (std::size_t j = 0; j < joint_names.size(); ++j) joint_of[joint_names[j]] = static_cast<int>(j);
  for (std::size_t k = 0; k < movable_objects.size(); ++k) object_of[movable_objects[k].first] = static_cast<int>(k);
  std::vector<int> joint_col(joint_names.size(), -1);
  std::map<int, std::array<int, 6>> object_cols;  // object slot -> columns
  std::map<std::string, int> seen;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string name(header[c]);
    if (name.empty()) return Error{where(header_line) + "column " + std::to_string(c + 1) + " has no name"};
    if (seen.count(name)) return Error{where(header_line) + "column \"" + name + "\" appears twice"};
    seen[name] = static_cast<int>(c);
    if (name == "time_s") {
      role[c] = -1;
      t.has_time = true;
      continue;
    }
    if (auto it = joint_of.find(name); it != joint_of.end()) {
      role[c] = it->second;
      joint_col[it->second] = static_cast<int>(c);
      continue;
    }
    const std::size_t dot = name.rfind('.');
    if (dot != std::string::npos) {
      const std::string obj = name.substr(0, dot), field = name.substr(dot + 1);
      int f = -1;
      for (int k = 0; k < 6; ++k)
        if (field == kPoseFields[k]) f = k;
      if (auto it = object_of.find(obj); it != object_of.end() && f >= 0) {
        auto& cols = object_cols.try_emplace(it->second, std::array<int, 6>{-1, -1, -1, -1, -1, -1}).first->second;
        cols[f] = static_cast<int>(c);
        role[c] = -2;
        continue;
      }
      if (f >= 0) return Error{where(header_line) + "column \"" + name + "\": the scene has no movable object \"" + obj + "\""};
    }
    return Error{where(header_line) + "column \"" + name + "\": the scene has no joint of that name (expected robot/joint, e.g. \"" +
                 (joint_names.empty() ? std::string("left/j1") : joint_names[0]) + "\", or time_s, or object.x_m ...)"};
  }
  for (std::size_t j = 0; j < joint_names.size(); ++j)
    if (joint_col[j] < 0) return Error{where(header_line) + "no column for joint \"" + joint_names[j] + "\""};
  for (const auto& [slot, cols] : object_cols) {
    t.object_ids.push_back(movable_objects[slot].second);
    for (int k = 0; k < 6; ++k)
      if (cols[k] < 0)
        return Error{where(header_line) + "object \"" + movable_objects[slot].first + "\" needs all six pose columns; missing ." +
                     kPoseFields[k]};
  }

  for (++li; li < lines.size(); ++li) {
    const std::string_view ln = lines[li];
    if (ln.empty() || ln == "\r" || ln[0] == '#') continue;
    const int line = static_cast<int>(li) + 1;
    const auto fields = SplitCsv(ln);
    if (fields.size() != header.size())
      return Error{where(line) + "expected " + std::to_string(header.size()) + " columns, got " + std::to_string(fields.size())};
    std::vector<double> q(joint_names.size());
    std::vector<std::array<double, 6>> poses(object_cols.size());
    double time = 0;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double x = 0;
      const auto r = std::from_chars(fields[c].data(), fields[c].data() + fields[c].size(), x);
      if (r.ec != std::errc() || r.ptr != fields[c].data() + fields[c].size())
        return Error{where(line) + "column \"" + std::string(header[c]) + "\": \"" + std::string(fields[c]) + "\" is not a number"};
      if (!std::isfinite(x))
        return Error{where(line) + "column \"" + std::string(header[c]) + "\": " + std::string(fields[c]) +
                     " is not a position (NaN or infinite)"};
      if (role[c] == -1) time = x;
      else if (role[c] >= 0) q[role[c]] = x;
    }
    std::size_t k = 0;
    for (const auto& [slot, cols] : object_cols) {
      for (int f = 0; f < 6; ++f) {
        double x = 0;
        std::from_chars(fields[cols[f]].data(), fields[cols[f]].data() + fields[cols[f]].size(), x);
        poses[k][f] = x;
      }
      ++k;
    }
    t.joints.push_back(std::move(q));
    t.object_poses.push_back(std::move(poses));
    t.time_s.push_back(time);
    t.line.push_back(line);
  }
  if (t.joints.empty()) return Error{source + ": the trace has a header but no rows"};
  return t;
}

Result<Trace> LoadTrace(const std::string& path, const std::vector<std::string>& joint_names,
                        const std::vector<std::pair<std::string, int>>& movable_objects) {
  auto text = ReadFile(path);
  if (!text) return text.error();
  return ParseTrace(text.value(), path, joint_names, movable_objects);
}

}  // namespace octoguard
