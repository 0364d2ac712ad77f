// The trace reader: see include/octoguard/io/trace.h and docs/formats.md.
#include "octoguard/io/trace.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>

namespace octoguard {

void SplitCsv(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      std::string_view f = line.substr(start, i - start);
      while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
      while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
      out->push_back(f);
      start = i + 1;
    }
  }
}

// --- LineSource --------------------------------------------------------------

Result<LineSource> LineSource::OpenFile(const std::string& path) {
  LineSource s;
  s.f_ = std::fopen(path.c_str(), "rb");
  if (!s.f_) return Error{path + ": cannot open the file: " + std::strerror(errno)};
  s.path_ = path;
  s.buf_.reserve(4096);
  s.chunk_.resize(1 << 16);
  return s;
}

LineSource LineSource::OfText(std::string_view text, const std::string& source) {
  LineSource s;
  s.text_ = text;
  s.path_ = source;
  return s;
}

LineSource::LineSource(LineSource&& o) noexcept
    : f_(o.f_), text_(o.text_), pos_(o.pos_), buf_(std::move(o.buf_)), chunk_(std::move(o.chunk_)),
      chunk_pos_(o.chunk_pos_), chunk_len_(o.chunk_len_), line_no_(o.line_no_), first_(o.first_),
      path_(std::move(o.path_)) {
  o.f_ = nullptr;
}
LineSource& LineSource::operator=(LineSource&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    f_ = o.f_;
    o.f_ = nullptr;
    text_ = o.text_;
    pos_ = o.pos_;
    buf_ = std::move(o.buf_);
    chunk_ = std::move(o.chunk_);
    chunk_pos_ = o.chunk_pos_;
    chunk_len_ = o.chunk_len_;
    line_no_ = o.line_no_;
    first_ = o.first_;
    path_ = std::move(o.path_);
  }
  return *this;
}
LineSource::~LineSource() {
  if (f_) std::fclose(f_);
}

Result<bool> LineSource::Next(std::string_view* line) {
  const auto too_long = [this] {
    return Error{path_ + ":" + std::to_string(line_no_) + ": the line is longer than " +
                 std::to_string(kMaxCsvLineBytes) + " bytes (docs/formats.md, \"Limits\")"};
  };
  if (!f_) {
    if (pos_ > text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
    if (nl == std::string_view::npos && pos_ == text_.size()) {
      pos_ = text_.size() + 1;
      return false;
    }
    *line = text_.substr(pos_, end - pos_);
    pos_ = nl == std::string_view::npos ? text_.size() + 1 : nl + 1;
    ++line_no_;
    if (line->size() > kMaxCsvLineBytes) return too_long();
  } else {
    buf_.clear();
    bool any = false;
    for (;;) {
      if (chunk_pos_ == chunk_len_) {
        chunk_len_ = std::fread(chunk_.data(), 1, chunk_.size(), f_);
        chunk_pos_ = 0;
        if (chunk_len_ == 0) break;
      }
      any = true;
      const char* start = chunk_.data() + chunk_pos_;
      const std::size_t avail = chunk_len_ - chunk_pos_;
      const void* nl = std::memchr(start, '\n', avail);
      const std::size_t take = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - start) : avail;
      if (buf_.size() + take > kMaxCsvLineBytes) {
        ++line_no_;
        return too_long();
      }
      buf_.append(start, take);
      chunk_pos_ += take + (nl ? 1 : 0);
      if (nl) break;
    }
    if (std::ferror(f_)) return Error{path_ + ": read error: " + std::strerror(errno)};
    if (!any) return false;
    ++line_no_;
    *line = buf_;
  }
  if (first_) {
    first_ = false;
    if (line->substr(0, 3) == "\xEF\xBB\xBF") line->remove_prefix(3);  // a UTF-8 byte-order mark
  }
  return true;
}

// --- TraceReader -------------------------------------------------------------

namespace {

constexpr const char* kPoseFields[6] = {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};

// Blank (only spaces, tabs and a CR) or a comment.
bool Skipped(std::string_view ln) {
  if (!ln.empty() && ln[0] == '#') return true;
  for (const char c : ln)
    if (c != ' ' && c != '\t' && c != '\r') return false;
  return true;
}

}  // namespace

struct TraceReader::Impl {
  LineSource lines = LineSource::OfText({});
  std::string source;
  std::vector<std::string> header;
  // Column roles: -1 time, >= 0 joint index, -2 an object pose field.
  std::vector<int> role;
  std::vector<int> object_ids;
  std::vector<std::array<int, 6>> object_cols;  // per object slot (object_ids order)
  std::size_t njoints = 0;
  bool has_time = false;
  std::size_t rows = 0;
  std::vector<std::string_view> fields;
  std::vector<double> values;

  std::string Where(int line) const { return source + ":" + std::to_string(line) + ": "; }

  std::optional<Error> ReadHeader(const std::vector<std::string>& joint_names,
                                  const std::vector<std::pair<std::string, int>>& movable_objects) {
    std::string_view ln;
    for (;;) {
      auto more = lines.Next(&ln);
      if (!more) return more.error();
      if (!more.value()) return Error{source + ": empty trace: expected a header line naming the columns"};
      if (!Skipped(ln)) break;
    }
    const int header_line = lines.line_no();
    SplitCsv(ln, &fields);
    for (const auto f : fields) header.emplace_back(f);
    role.assign(header.size(), 0);
    njoints = joint_names.size();
    std::map<std::string, int> joint_of, object_of;
    for (std::size_t j = 0; j < joint_names.size(); ++j) joint_of[joint_names[j]] = static_cast<int>(j);
    for (std::size_t k = 0; k < movable_objects.size(); ++k) object_of[movable_objects[k].first] = static_cast<int>(k);
    std::vector<int> joint_col(joint_names.size(), -1);
    std::map<int, std::array<int, 6>> cols_of;  // object slot -> columns
    std::map<std::string, int> seen;
    for (std::size_t c = 0; c < header.size(); ++c) {
      const std::string& name = header[c];
      if (name.empty()) return Error{Where(header_line) + "column " + std::to_string(c + 1) + " has no name"};
      if (seen.count(name)) return Error{Where(header_line) + "column \"" + name + "\" appears twice"};
      seen[name] = static_cast<int>(c);
      if (name == "time_s") {
        role[c] = -1;
        has_time = true;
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
          auto& cols = cols_of.try_emplace(it->second, std::array<int, 6>{-1, -1, -1, -1, -1, -1}).first->second;
          cols[f] = static_cast<int>(c);
          role[c] = -2;
          continue;
        }
        if (f >= 0)
          return Error{Where(header_line) + "column \"" + name + "\": the scene has no movable object \"" + obj + "\""};
      }
      std::string hint;
      if (name.find('{') != std::string::npos || name.find('"') != std::string::npos)
        hint = " (this looks like JSON: is it the scene? The order is SCENE.json TRACE.csv)";
      return Error{Where(header_line) + "column \"" + name +
                   "\": the scene has no joint of that name (expected robot/joint, e.g. \"" +
                   (joint_names.empty() ? std::string("left/j1") : joint_names[0]) + "\", or time_s, or object.x_m ...)" +
                   hint};
    }
    for (std::size_t j = 0; j < joint_names.size(); ++j)
      if (joint_col[j] < 0) return Error{Where(header_line) + "no column for joint \"" + joint_names[j] + "\""};
    for (const auto& [slot, cols] : cols_of) {
      object_ids.push_back(movable_objects[slot].second);
      object_cols.push_back(cols);
      for (int k = 0; k < 6; ++k)
        if (cols[k] < 0)
          return Error{Where(header_line) + "object \"" + movable_objects[slot].first +
                       "\" needs all six pose columns; missing ." + kPoseFields[k]};
    }
    values.resize(header.size());
    return std::nullopt;
  }

  Result<bool> Next(TraceRow* row) {
    std::string_view ln;
    for (;;) {
      auto more = lines.Next(&ln);
      if (!more) return more.error();
      if (!more.value()) return false;
      if (!Skipped(ln)) break;
    }
    const int line = lines.line_no();
    SplitCsv(ln, &fields);
    if (fields.size() != header.size())
      return Error{Where(line) + "expected " + std::to_string(header.size()) + " columns, got " + std::to_string(fields.size())};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double x = 0;
      const auto r = std::from_chars(fields[c].data(), fields[c].data() + fields[c].size(), x);
      if (r.ec != std::errc() || r.ptr != fields[c].data() + fields[c].size())
        return Error{Where(line) + "column \"" + header[c] + "\": \"" + std::string(fields[c]) + "\" is not a number"};
      if (!std::isfinite(x))
        return Error{Where(line) + "column \"" + header[c] + "\": " + std::string(fields[c]) +
                     " is not a position (NaN or infinite)"};
      values[c] = x;
    }
    row->joints.resize(njoints);
    row->poses.resize(object_cols.size());
    row->time_s = 0;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (role[c] == -1) row->time_s = values[c];
      else if (role[c] >= 0) row->joints[role[c]] = values[c];
    }
    for (std::size_t k = 0; k < object_cols.size(); ++k)
      for (int f = 0; f < 6; ++f) row->poses[k][f] = values[object_cols[k][f]];
    row->line = line;
    ++rows;
    return true;
  }
};

TraceReader::TraceReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TraceReader::TraceReader(TraceReader&&) noexcept = default;
TraceReader& TraceReader::operator=(TraceReader&&) noexcept = default;
TraceReader::~TraceReader() = default;

Result<TraceReader> TraceReader::Open(const std::string& path, const std::vector<std::string>& joint_names,
                                      const std::vector<std::pair<std::string, int>>& movable_objects) {
  auto src = LineSource::OpenFile(path);
  if (!src) return src.error();
  auto impl = std::make_unique<Impl>();
  impl->lines = std::move(src).value();
  impl->source = path;
  if (auto e = impl->ReadHeader(joint_names, movable_objects)) return *e;
  return TraceReader(std::move(impl));
}

Result<TraceReader> TraceReader::FromText(std::string_view text, const std::string& source,
                                          const std::vector<std::string>& joint_names,
                                          const std::vector<std::pair<std::string, int>>& movable_objects) {
  auto impl = std::make_unique<Impl>();
  impl->lines = LineSource::OfText(text, source);
  impl->source = source;
  if (auto e = impl->ReadHeader(joint_names, movable_objects)) return *e;
  return TraceReader(std::move(impl));
}

Result<bool> TraceReader::Next(TraceRow* row) { return impl_->Next(row); }
bool TraceReader::has_time() const { return impl_->has_time; }
const std::vector<int>& TraceReader::object_ids() const { return impl_->object_ids; }
const std::string& TraceReader::source() const { return impl_->source; }
std::size_t TraceReader::rows() const { return impl_->rows; }

// --- whole traces --------------------------------------------------------------

namespace {

Result<Trace> ReadAll(Result<TraceReader> reader) {
  if (!reader) return reader.error();
  TraceReader& r = reader.value();
  Trace t;
  t.source = r.source();
  t.has_time = r.has_time();
  t.object_ids = r.object_ids();
  TraceRow row;
  for (;;) {
    auto more = r.Next(&row);
    if (!more) return more.error();
    if (!more.value()) break;
    t.joints.push_back(row.joints);
    t.object_poses.push_back(row.poses);
    t.time_s.push_back(row.time_s);
    t.line.push_back(row.line);
  }
  if (t.joints.empty()) return Error{t.source + ": the trace has a header but no rows"};
  return t;
}

}  // namespace

Result<Trace> ParseTrace(std::string_view text, const std::string& source, const std::vector<std::string>& joint_names,
                         const std::vector<std::pair<std::string, int>>& movable_objects) {
  return ReadAll(TraceReader::FromText(text, source, joint_names, movable_objects));
}

Result<Trace> LoadTrace(const std::string& path, const std::vector<std::string>& joint_names,
                        const std::vector<std::pair<std::string, int>>& movable_objects) {
  return ReadAll(TraceReader::Open(path, joint_names, movable_objects));
}

}  // namespace octoguard
