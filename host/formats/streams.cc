// Readers and the writer for recorded joint streams (docs/formats.md).

#include "formats/streams.h"
#include "formats/file_kind.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <functional>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <system_error>
#include <utility>

namespace beckon::host {
namespace {

// --- names ---------------------------------------------------------------------------------

constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "HIP_CENTER",     "SPINE",         "SHOULDER_CENTER", "HEAD",           "SHOULDER_LEFT",
    "ELBOW_LEFT",     "WRIST_LEFT",    "HAND_LEFT",       "SHOULDER_RIGHT", "ELBOW_RIGHT",
    "WRIST_RIGHT",    "HAND_RIGHT",    "HIP_LEFT",        "KNEE_LEFT",      "ANKLE_LEFT",
    "FOOT_LEFT",      "HIP_RIGHT",     "KNEE_RIGHT",      "ANKLE_RIGHT",    "FOOT_RIGHT",
    "SPINE_SHOULDER", "HAND_TIP_LEFT", "THUMB_LEFT",      "HAND_TIP_RIGHT", "THUMB_RIGHT",
};

// Lower case without '_' and '-': the form ParseJoint compares.
std::string Normalize(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '_' || c == '-') continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

// Exact canonical name → joint (the beckon CSV header is strict).
std::optional<Joint> CanonicalJoint(std::string_view name) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (kJointNames[i] == name) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

std::string Quoted(std::string_view text) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  out.append(text.substr(0, kMaxShown));
  if (text.size() > kMaxShown) out.append("...");
  out.push_back('\'');
  return out;
}

// --- text ----------------------------------------------------------------------------------

struct Line {
  std::string_view text;
  std::size_t number = 0;  // 1-based
};

bool IsSpace(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

// Limits that keep a wrong or hostile file from exhausting memory or time. A 30 Hz Kinect v2
// recording is about 108 MB an hour; its longest line (101 fields) about 1.5 KB.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;  // 1 GiB
constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;        // 1 MiB

/// Only a regular file is read (issue 24): a device (/dev/zero, /dev/urandom) never ends and a
/// FIFO blocks until someone writes. O_NONBLOCK so that opening a FIFO does not wait for a
/// writer; the kind is then known from fstat before a byte is read.
std::string ReadWholeFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ReadError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw ReadError(path, 0, std::string("cannot stat: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ReadError(path, 0, "cannot open: is a directory");
  if (!S_ISREG(st.st_mode)) {
    throw ReadError(path, 0,
                    std::string("is ") + FileKindName(st.st_mode) + ", not a regular file: a recording must be a file (copy it to one)");
  }
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > kMaxFileBytes) {
    throw ReadError(path, 0,
                    "file is " + std::to_string(size) + " bytes; a recording may have at most " +
                        std::to_string(kMaxFileBytes) + " (1 GiB): split it");
  }
  // One read into a string of the file's size (no second copy), then chunks for whatever the
  // file grew by meanwhile; at most kMaxFileBytes either way.
  std::string content(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  char chunk[65536];
  for (;;) {
    char* into = done < content.size() ? content.data() + done : chunk;
    const std::size_t room = done < content.size() ? content.size() - done : sizeof chunk;
    const ssize_t n = ::read(fd, into, room);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ReadError(path, 0, std::string("cannot read: ") + std::strerror(errno));
    if (n == 0) break;
    if (into == chunk) {
      content.append(chunk, static_cast<std::size_t>(n));
      if (content.size() > kMaxFileBytes) {
        throw ReadError(path, 0, "more than " + std::to_string(kMaxFileBytes) + " bytes (1 GiB); split it");
      }
    }
    done += static_cast<std::size_t>(n);
  }
  content.resize(done);
  return content;
}

// Splits on CRLF, LF and lone CR (each is one line end). Rejects control bytes (binary data).
// Warns once if a file mixes line-end styles. The returned views point into `content`.
std::vector<Line> SplitLines(const std::string& path, std::string_view content, std::vector<Diagnostic>& warnings) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (content.substr(0, kBom.size()) == kBom) content.remove_prefix(kBom.size());
  enum Ending : std::size_t { kNone, kLf, kCrLf, kCr };
  constexpr std::array<std::string_view, 4> kEndingName = {"", "LF", "CRLF", "CR"};
  Ending first_style = kNone;
  bool warned = false;
  std::vector<Line> lines;
  std::size_t start = 0;
  std::size_t number = 1;
  for (std::size_t i = 0; i <= content.size(); ++i) {
    const bool at_end = i == content.size();
    const char c = at_end ? '\n' : content[i];
    if (c != '\n' && c != '\r') {
      if (i - start >= kMaxLineBytes) {
        throw ReadError(path, number,
                        "line is longer than " + std::to_string(kMaxLineBytes) +
                            " bytes (1 MiB); this is not a joint stream (its rows are about 1 KB)");
      }
      const auto byte = static_cast<unsigned char>(c);
      if ((byte < 0x20 && c != '\t') || byte == 0x7F) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(byte));
        throw ReadError(path, number,
                        std::string("binary data: control byte ") + hex + " at column " +
                            std::to_string(i - start + 1) + "; this is not a text stream");
      }
      continue;
    }
    if (at_end && start == content.size()) break;  // no partial last line
    lines.push_back({content.substr(start, i - start), number});
    if (!at_end) {
      Ending style = kLf;
      if (c == '\r') {
        style = (i + 1 < content.size() && content[i + 1] == '\n') ? kCrLf : kCr;
        if (style == kCrLf) ++i;
      }
      if (first_style == kNone) {
        first_style = style;
      } else if (style != first_style && !warned) {
        warnings.push_back({path, number,
                            "mixed line ends (" + std::string(kEndingName[first_style]) + " before, " +
                                std::string(kEndingName[style]) + " here); every CRLF, LF and lone CR ends one line"});
        warned = true;
      }
    }
    start = i + 1;
    ++number;
  }
  return lines;
}

std::vector<std::string_view> SplitOn(std::string_view text, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    fields.push_back(Trim(text.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) return fields;
    start = end + 1;
  }
}

std::vector<std::string_view> SplitWhitespace(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !IsSpace(text[i])) ++i;
    if (i > start) fields.push_back(text.substr(start, i - start));
  }
  return fields;
}

// --- numbers -------------------------------------------------------------------------------

enum class Parsed { kOk, kEmpty, kNotNumber, kNonFinite, kOutOfRange };

Parsed ParseInt64(std::string_view text, std::int64_t* out) {
  if (text.empty()) return Parsed::kEmpty;
  if (text.front() == '+') text.remove_prefix(1);
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  if (ec == std::errc::result_out_of_range) return Parsed::kOutOfRange;
  if (ec != std::errc() || end != text.data() + text.size()) return Parsed::kNotNumber;
  return Parsed::kOk;
}

Parsed ParseFloat(std::string_view text, float* out) {
  if (text.empty()) return Parsed::kEmpty;
  if (text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) return Parsed::kOutOfRange;
  if (ec != std::errc() || end != text.data() + text.size()) return Parsed::kNotNumber;
  if (!std::isfinite(value)) return Parsed::kNonFinite;
  if (std::fabs(value) > static_cast<double>(std::numeric_limits<float>::max())) return Parsed::kOutOfRange;
  *out = static_cast<float>(value);
  return Parsed::kOk;
}

// Parses the fields of one line; throws ReadError naming the line and the field
// ("field 47 (HAND_RIGHT.y) is not finite: 'nan'"). `columns` names every field index.
class LineParser {
 public:
  LineParser(const std::string& path, const Line& line, const std::vector<std::string_view>& fields,
             const std::vector<std::string>& columns)
      : path_(path), line_(line), fields_(fields), columns_(columns) {}

  [[noreturn]] void Fail(const std::string& reason) const { throw ReadError(path_, line_.number, reason); }

  // "field 5 (HIP_CENTER.w)". Precondition: i < fields.size() == columns.size().
  std::string What(std::size_t i) const { return "field " + std::to_string(i + 1) + " (" + columns_[i] + ")"; }

  std::int64_t Int(std::size_t i) const {
    std::int64_t value = 0;
    Check(ParseInt64(fields_[i], &value), i, "an integer");
    return value;
  }

  float Float(std::size_t i) const {
    float value = 0.0F;
    Check(ParseFloat(fields_[i], &value), i, "a number");
    return value;
  }

  /// A position coordinate in metres: a number no body sensor reports beyond
  /// kMaxPlausibleMetres is refused like a non-finite one (it would poison the scaling ranges).
  float Metres(std::size_t i) const {
    const float value = Float(i);
    if (std::fabs(value) > kMaxPlausibleMetres) {
      Fail(What(i) + " is not a plausible position: " + Quoted(fields_[i]) + " m (at most " +
           std::to_string(static_cast<int>(kMaxPlausibleMetres)) + " m from the sensor)");
    }
    return value;
  }

 private:
  void Check(Parsed result, std::size_t i, const char* expected) const {
    switch (result) {
      case Parsed::kOk:
        return;
      case Parsed::kEmpty:
        Fail(What(i) + " is empty");
      case Parsed::kNotNumber:
        Fail(What(i) + " is not " + expected + ": " + Quoted(fields_[i]));
      case Parsed::kNonFinite:
        Fail(What(i) + " is not finite: " + Quoted(fields_[i]));
      case Parsed::kOutOfRange:
        Fail(What(i) + " is out of range: " + Quoted(fields_[i]));
    }
    Fail(What(i) + ": unreadable");
  }

  const std::string& path_;
  const Line& line_;
  const std::vector<std::string_view>& fields_;
  const std::vector<std::string>& columns_;
};

// Column names of a fixed layout: the timestamp, then per joint "<JOINT>.<suffix>" for each suffix.
std::vector<std::string> FixedColumns(std::string timestamp, std::size_t joints,
                                      std::initializer_list<const char*> suffixes) {
  std::vector<std::string> columns = {std::move(timestamp)};
  for (std::size_t j = 0; j < joints; ++j) {
    for (const char* suffix : suffixes) columns.push_back(std::string(JointName(static_cast<Joint>(j))) + "." + suffix);
  }
  return columns;
}

// --- common frame bookkeeping --------------------------------------------------------------

class FrameBuilder {
 public:
  explicit FrameBuilder(Recording& recording) : rec_(recording) {}

  // Appends a frame's timestamp; duplicates and backward steps are errors.
  void Begin(std::int64_t timestamp_us, const Line& line) {
    if (!rec_.timestamps_us.empty()) {
      const std::int64_t previous = rec_.timestamps_us.back();
      if (timestamp_us == previous) {
        throw ReadError(rec_.path, line.number,
                        "duplicate timestamp " + std::to_string(timestamp_us) + " us (line " +
                            std::to_string(previous_line_) + " has it too); timestamps must increase");
      }
      if (timestamp_us < previous) {
        throw ReadError(rec_.path, line.number,
                        "timestamp goes backwards: " + std::to_string(timestamp_us) + " us after " +
                            std::to_string(previous) + " us on line " + std::to_string(previous_line_));
      }
    }
    rec_.timestamps_us.push_back(timestamp_us);
    previous_line_ = line.number;
  }

  // Appends one joint of the current frame.
  void Joint3(const Point3& p, bool tracked) {
    rec_.positions.push_back(p);
    rec_.tracked.push_back(tracked ? 1 : 0);
  }

 private:
  Recording& rec_;
  std::size_t previous_line_ = 0;
};

bool AllZero(const Point3& p) { return p[0] == 0.0F && p[1] == 0.0F && p[2] == 0.0F; }

void WarnBlank(const std::string& path, const Line& line, std::vector<Diagnostic>& warnings) {
  warnings.push_back({path, line.number, "blank line skipped"});
}

void RequireFrames(const Recording& rec, std::size_t line) {
  if (rec.frame_count() == 0) throw ReadError(rec.path, line, "no frames: the file holds no data rows");
}

// "G3  Push right" → id 3, "Push right"; anything else → no id, the text itself.
void ParseLabel(std::string_view label, Tag& tag) {
  label = Trim(label);
  tag.msrc_gesture_id.reset();
  std::size_t digits = 0;
  if (label.size() >= 2 && (label[0] == 'G' || label[0] == 'g')) {
    while (1 + digits < label.size() && std::isdigit(static_cast<unsigned char>(label[1 + digits])) != 0) ++digits;
  }
  const std::size_t after = 1 + digits;
  if (digits > 0 && digits <= 4 && (after == label.size() || IsSpace(label[after]))) {
    int id = 0;
    std::from_chars(label.data() + 1, label.data() + after, id);
    tag.msrc_gesture_id = id;
    label = Trim(label.substr(after));
  }
  tag.gesture = std::string(label);
}

// --- MSRC-12 -------------------------------------------------------------------------------

constexpr std::size_t kMsrcFields = 1 + kKinect1JointCount * 4;

// Where an MSRC-12 recording's tags come from. Asked only once the frames are read, so a
// file's frame errors come before its tagstream's, as they always did.
struct TagSource {
  /// The tagstream's name and text, or nullopt (then `missing` is the warning).
  std::function<std::optional<std::pair<std::string, std::string>>()> read;
  std::string missing;
};

void ReadMsrcTagstream(Recording& rec, const TagSource& source) {
  const std::optional<std::pair<std::string, std::string>> tags = source.read ? source.read() : std::nullopt;
  if (!tags) {
    rec.warnings.push_back({rec.path, 0, source.missing});
    return;
  }
  const std::string& tags_path = tags->first;
  const std::string& content = tags->second;
  rec.tags_path = tags_path;
  const std::vector<Line> lines = SplitLines(tags_path, content, rec.warnings);
  const std::int64_t t_first = rec.timestamps_us.front();
  const std::int64_t t_last = rec.timestamps_us.back();
  bool header_seen = false;
  for (const Line& line : lines) {
    const std::string_view text = Trim(line.text);
    if (text.empty()) {
      WarnBlank(tags_path, line, rec.warnings);
      continue;
    }
    const std::size_t semicolon = text.find(';');
    const std::string_view tick_text = Trim(text.substr(0, semicolon));
    if (!header_seen) {
      header_seen = true;
      if (Normalize(text) == "xqpctick;tag") continue;
      std::int64_t probe = 0;
      if (semicolon == std::string_view::npos || ParseInt64(tick_text, &probe) != Parsed::kOk) {
        rec.warnings.push_back(
            {tags_path, line.number, "unexpected header " + Quoted(text) + " skipped (expected XQPCTick;Tag)"});
        continue;
      }
      rec.warnings.push_back({tags_path, line.number, "header XQPCTick;Tag missing; reading this line as a tag"});
    }
    if (semicolon == std::string_view::npos) {
      rec.warnings.push_back(
          {tags_path, line.number, "tag line skipped: no ';' between tick and tag: " + Quoted(text)});
      continue;
    }
    std::int64_t tick = 0;
    const Parsed parsed = ParseInt64(tick_text, &tick);
    constexpr std::int64_t kTicksPerMs = 49875;  // usec = (tick * 1000 + 49875 / 2) / 49875
    constexpr std::int64_t kMaxTick = (std::numeric_limits<std::int64_t>::max() - kTicksPerMs / 2) / 1000;
    if (parsed != Parsed::kOk || tick < 0 || tick > kMaxTick) {
      rec.warnings.push_back(
          {tags_path, line.number, "tag line skipped: tick is not a non-negative integer: " + Quoted(tick_text)});
      continue;
    }
    Tag tag;
    tag.timestamp_us = (tick * 1000 + kTicksPerMs / 2) / kTicksPerMs;
    tag.line = line.number;
    ParseLabel(text.substr(semicolon + 1), tag);
    if (tag.gesture.empty() && !tag.msrc_gesture_id) {
      rec.warnings.push_back({tags_path, line.number, "tag line skipped: no gesture after the tick"});
      continue;
    }
    if (tag.timestamp_us < t_first || tag.timestamp_us > t_last) {
      throw ReadError(tags_path, line.number,
                      "tag at " + std::to_string(tag.timestamp_us) + " us (tick " + std::to_string(tick) +
                          ") lies outside the recording's time span [" + std::to_string(t_first) + ", " +
                          std::to_string(t_last) + "] us of " + rec.path);
    }
    rec.tags.push_back(std::move(tag));
  }
  if (!header_seen) rec.warnings.push_back({tags_path, 0, "tagstream is empty: the recording has no tags"});
}

void ReadMsrc(Recording& rec, const std::vector<Line>& lines, const TagSource& tags) {
  for (std::size_t j = 0; j < kKinect1JointCount; ++j) rec.joints.push_back(static_cast<Joint>(j));
  const std::vector<std::string> columns = FixedColumns("timestamp_us", kKinect1JointCount, {"x", "y", "z", "w"});
  FrameBuilder frames(rec);
  std::size_t last_line = 0;
  for (const Line& line : lines) {
    last_line = line.number;
    const std::vector<std::string_view> fields = SplitWhitespace(line.text);
    if (fields.empty()) {
      WarnBlank(rec.path, line, rec.warnings);
      continue;
    }
    const LineParser parse(rec.path, line, fields, columns);
    if (fields.size() != kMsrcFields) {
      parse.Fail("expected 81 space separated numbers (timestamp, then 20 joints x (x y z w)), found " +
                 std::to_string(fields.size()));
    }
    frames.Begin(parse.Int(0), line);
    for (std::size_t j = 0; j < kKinect1JointCount; ++j) {
      const Point3 p = {parse.Metres(1 + 4 * j), parse.Metres(2 + 4 * j), parse.Metres(3 + 4 * j)};
      parse.Float(4 + 4 * j);  // w: checked, not kept
      frames.Joint3(p, !AllZero(p));
    }
  }
  RequireFrames(rec, last_line);
  ReadMsrcTagstream(rec, tags);
}

// --- Kinect v2 (KinectReader CSV) ----------------------------------------------------------

void ReadKinect2(Recording& rec, const std::vector<Line>& lines) {
  constexpr std::size_t kValues = 1 + kJointCount * 4;
  for (std::size_t j = 0; j < kJointCount; ++j) rec.joints.push_back(static_cast<Joint>(j));
  const std::vector<std::string> columns =
      FixedColumns("timestamp, 100 ns units", kJointCount, {"X", "Y", "Z", "TrackingState"});
  FrameBuilder frames(rec);
  std::size_t last_line = 0;
  for (const Line& line : lines) {
    last_line = line.number;
    if (Trim(line.text).empty()) {
      WarnBlank(rec.path, line, rec.warnings);
      continue;
    }
    std::vector<std::string_view> fields = SplitOn(line.text, ',');
    if (fields.size() > 1 && fields.back().empty()) fields.pop_back();  // the trailing comma
    const LineParser parse(rec.path, line, fields, columns);
    if (fields.size() != kValues) {
      parse.Fail("expected 101 comma separated values (timestamp, then 25 joints x (X,Y,Z,TrackingState)), found " +
                 std::to_string(fields.size()));
    }
    const std::int64_t ticks = parse.Int(0);
    if (ticks < 0) parse.Fail(parse.What(0) + " is negative: " + Quoted(fields[0]));
    frames.Begin(ticks / 10 + (ticks % 10 >= 5 ? 1 : 0), line);  // to µs, rounded half up
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const Point3 p = {parse.Metres(1 + 4 * j), parse.Metres(2 + 4 * j), parse.Metres(3 + 4 * j)};
      const std::int64_t state = parse.Int(4 + 4 * j);
      if (state < 0 || state > 2)
        parse.Fail(parse.What(4 + 4 * j) + " must be 0, 1 or 2: " + Quoted(fields[4 + 4 * j]));
      frames.Joint3(p, state != 0);
    }
  }
  RequireFrames(rec, last_line);
}

// --- beckon CSV ----------------------------------------------------------------------------

constexpr std::string_view kTimestampColumn = "timestamp_us";
constexpr std::string_view kGestureColumn = "gesture";

void ReadBeckonCsv(Recording& rec, const std::vector<Line>& lines) {
  auto it = lines.begin();
  while (it != lines.end() && Trim(it->text).empty()) {
    WarnBlank(rec.path, *it, rec.warnings);
    ++it;
  }
  if (it == lines.end()) throw ReadError(rec.path, 0, "file is empty");
  const Line& header_line = *it++;
  const std::vector<std::string_view> columns = SplitOn(header_line.text, ',');
  const std::vector<std::string> column_names(columns.begin(), columns.end());
  const LineParser header(rec.path, header_line, columns, column_names);
  if (columns[0] != kTimestampColumn) {
    header.Fail("the header must start with " + std::string(kTimestampColumn) + ", found " + Quoted(columns[0]));
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].empty()) header.Fail("column " + std::to_string(c + 1) + " has no name");
  }
  const bool has_gesture = columns.size() > 1 && columns.back() == kGestureColumn;
  const std::size_t joint_end = columns.size() - (has_gesture ? 1 : 0);
  if ((joint_end - 1) % 3 != 0 || joint_end == 1) {
    header.Fail(
        "after timestamp_us the header needs <JOINT>.x,<JOINT>.y,<JOINT>.z triples (at least one)"
        " and optionally a last column gesture; found " +
        std::to_string(joint_end - 1) + " joint columns");
  }
  for (std::size_t c = 1; c < joint_end; c += 3) {
    const std::string_view first = columns[c];
    const std::size_t dot = first.rfind('.');
    const std::string_view name = first.substr(0, dot);
    const std::optional<Joint> joint = CanonicalJoint(name);
    const std::string where = "column " + std::to_string(c + 1) + " " + Quoted(first);
    if (columns[c] == kGestureColumn) header.Fail(where + ": gesture must be the last column");
    if (!joint) {
      header.Fail(where + ": unknown joint " + Quoted(name) +
                  " (use the canonical upper-case names, e.g. HAND_RIGHT; see docs/formats.md)");
    }
    if (rec.JointIndex(*joint)) header.Fail(where + ": joint " + std::string(name) + " appears twice");
    for (std::size_t a = 0; a < 3; ++a) {
      const std::string expected = std::string(name) + "." + "xyz"[a];
      if (columns[c + a] != expected) {
        header.Fail("column " + std::to_string(c + a + 1) + ": expected " + expected + ", found " +
                    Quoted(columns[c + a]));
      }
    }
    rec.joints.push_back(*joint);
  }
  FrameBuilder frames(rec);
  for (; it != lines.end(); ++it) {
    const Line& line = *it;
    if (Trim(line.text).empty()) {
      WarnBlank(rec.path, line, rec.warnings);
      continue;
    }
    const std::vector<std::string_view> fields = SplitOn(line.text, ',');
    const LineParser parse(rec.path, line, fields, column_names);
    if (fields.size() != columns.size()) {
      parse.Fail("expected " + std::to_string(columns.size()) + " comma separated fields as in the header (line " +
                 std::to_string(header_line.number) + "), found " + std::to_string(fields.size()));
    }
    frames.Begin(parse.Int(0), line);
    for (std::size_t c = 1; c < joint_end; c += 3) {
      const Point3 p = {parse.Metres(c), parse.Metres(c + 1), parse.Metres(c + 2)};
      frames.Joint3(p, !AllZero(p));
    }
    if (has_gesture && !fields.back().empty()) {
      Tag tag;
      tag.timestamp_us = rec.timestamps_us.back();
      tag.line = line.number;
      ParseLabel(fields.back(), tag);
      rec.tags.push_back(std::move(tag));
    }
  }
  RequireFrames(rec, header_line.number);
  if (!rec.tags.empty()) rec.tags_path = rec.path;
}

// --- detection -----------------------------------------------------------------------------

const Line* FirstDataLine(const std::vector<Line>& lines) {
  for (const Line& line : lines) {
    if (!Trim(line.text).empty()) return &line;
  }
  return nullptr;
}

StreamFormat DetectFromLines(const std::string& path, const std::vector<Line>& lines) {
  const Line* line = FirstDataLine(lines);
  if (line == nullptr) throw ReadError(path, 0, "file is empty (only blank lines)");
  const std::string_view text = Trim(line->text);
  const std::vector<std::string_view> comma_fields = SplitOn(text, ',');
  if (comma_fields[0] == kTimestampColumn) return StreamFormat::kBeckonCsv;
  // A number, even one the reader will refuse (nan, 1e999, or 12.5 for a timestamp).
  const auto numeric = [](std::string_view field) {
    float value = 0.0F;
    const Parsed p = ParseFloat(field, &value);
    return p == Parsed::kOk || p == Parsed::kNonFinite || p == Parsed::kOutOfRange;
  };
  if (comma_fields.size() > 1) {
    if (numeric(comma_fields[0])) return StreamFormat::kKinect2;
  } else {
    const std::vector<std::string_view> fields = SplitWhitespace(text);
    if (fields.size() > 1 && std::all_of(fields.begin(), fields.end(), numeric)) return StreamFormat::kMsrc12;
  }
  throw ReadError(path, line->number,
                  "unknown format: " + Quoted(text) +
                      " is neither a beckon CSV header (timestamp_us,...), a Kinect v2 row (comma separated "
                      "numbers) nor an MSRC-12 row (space separated numbers)");
}

// An empty text is an error, and so is UTF-16 (say so rather than "binary").
void CheckText(const std::string& name, std::string_view content) {
  if (content.empty()) throw ReadError(name, 0, "file is empty");
  if (content.rfind("\xFF\xFE", 0) == 0 || content.rfind("\xFE\xFF", 0) == 0) {
    throw ReadError(name, 1, "UTF-16 text; save it as UTF-8 or ASCII");
  }
}

// The file's tagstream: the .tagstream beside it, read when the frames are.
TagSource TagstreamBeside(const std::string& path) {
  const std::string tags_path = std::filesystem::path(path).replace_extension(".tagstream").string();
  TagSource source;
  source.missing = "no tagstream beside it (" + tags_path + "): the recording has no tags";
  source.read = [tags_path]() -> std::optional<std::pair<std::string, std::string>> {
    std::error_code ec;
    if (!std::filesystem::exists(tags_path, ec)) return std::nullopt;
    return std::make_pair(tags_path, ReadWholeFile(tags_path));
  };
  return source;
}

Recording Parse(const std::string& name, std::string_view content, StreamFormat format, const TagSource& tags) {
  CheckText(name, content);
  Recording rec;
  rec.path = name;
  const std::vector<Line> lines = SplitLines(name, content, rec.warnings);  // views into content
  rec.format = format == StreamFormat::kAuto ? DetectFromLines(name, lines) : format;
  switch (rec.format) {
    case StreamFormat::kMsrc12:
      ReadMsrc(rec, lines, tags);
      break;
    case StreamFormat::kKinect2:
      ReadKinect2(rec, lines);
      break;
    case StreamFormat::kBeckonCsv:
      ReadBeckonCsv(rec, lines);
      break;
    case StreamFormat::kAuto:
      break;
  }
  return rec;
}

// "G3 Push right" for a tag with an MSRC-12 id, else the gesture name; ParseLabel inverts it.
std::string TagLabel(const Tag& tag) {
  if (!tag.msrc_gesture_id) return tag.gesture;
  return "G" + std::to_string(*tag.msrc_gesture_id) + (tag.gesture.empty() ? "" : " ") + tag.gesture;
}

std::string FormatFloat(float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

// --- public API ----------------------------------------------------------------------------

std::string_view JointName(Joint joint) { return kJointNames[static_cast<std::size_t>(joint)]; }

std::optional<Joint> ParseJoint(std::string_view name) {
  const std::string wanted = Normalize(Trim(name));
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (!wanted.empty() && Normalize(kJointNames[i]) == wanted) return static_cast<Joint>(i);
  }
  return std::nullopt;
}

JointChoice JointChoice::Parse(std::string_view text) {
  if (Normalize(Trim(text)) == "activehand") return ActiveHand();
  if (const std::optional<Joint> joint = ParseJoint(text)) return Named(*joint);
  std::string message = "unknown joint " + Quoted(text) + ": use active-hand or a joint name (";
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (i > 0) message += ", ";
    message += kJointNames[i];
  }
  throw std::invalid_argument(message + "; any case, underscores optional)");
}

std::string JointChoice::ToString() const {
  return active_hand_ ? std::string("active-hand") : std::string(JointName(joint_));
}

std::string_view StreamFormatName(StreamFormat format) {
  switch (format) {
    case StreamFormat::kAuto:
      return "auto";
    case StreamFormat::kMsrc12:
      return "msrc12";
    case StreamFormat::kKinect2:
      return "kinect2";
    case StreamFormat::kBeckonCsv:
      return "beckon-csv";
  }
  return "?";
}

std::optional<StreamFormat> ParseStreamFormat(std::string_view name) {
  const std::string wanted = Normalize(Trim(name));
  if (wanted == "beckon") return StreamFormat::kBeckonCsv;
  for (StreamFormat f :
       {StreamFormat::kAuto, StreamFormat::kMsrc12, StreamFormat::kKinect2, StreamFormat::kBeckonCsv}) {
    if (Normalize(StreamFormatName(f)) == wanted) return f;
  }
  return std::nullopt;
}

std::string Diagnostic::ToString() const {
  return line == 0 ? file + ": " + reason : file + ":" + std::to_string(line) + ": " + reason;
}

ReadError::ReadError(std::string file, std::size_t line, std::string reason)
    : std::runtime_error(Diagnostic{file, line, reason}.ToString()), where_{std::move(file), line, std::move(reason)} {}

std::optional<std::size_t> Recording::JointIndex(Joint joint) const {
  const auto it = std::find(joints.begin(), joints.end(), joint);
  if (it == joints.end()) return std::nullopt;
  return static_cast<std::size_t>(it - joints.begin());
}

StreamFormat DetectFormat(const std::string& path) {
  std::vector<Diagnostic> ignored;
  const std::string content = ReadWholeFile(path);
  CheckText(path, content);
  return DetectFromLines(path, SplitLines(path, content, ignored));
}

Recording ReadRecording(const std::string& path, StreamFormat format) {
  return Parse(path, ReadWholeFile(path), format, TagstreamBeside(path));
}

Recording ParseRecording(const std::string& name, std::string_view content, StreamFormat format,
                         const std::optional<TagstreamText>& tagstream) {
  TagSource tags;
  tags.missing = "no tagstream given: the recording has no tags";
  if (tagstream) {
    tags.read = [&tagstream]() {
      return std::make_optional(std::make_pair(tagstream->name, std::string(tagstream->content)));
    };
  }
  return Parse(name, content, format, tags);
}

void WriteBeckonCsv(const Recording& recording, const std::string& path) {
  const std::string out = BeckonCsvText(recording, path);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(errno));
  file.write(out.data(), static_cast<std::streamsize>(out.size()));
  file.close();
  if (!file) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
}

std::string BeckonCsvText(const Recording& recording, const std::string& path) {
  const std::size_t joints = recording.joint_count();
  if (recording.frame_count() == 0 || joints == 0) {
    throw std::invalid_argument(path + ": a beckon CSV needs at least one frame and one joint");
  }
  if (!recording.IsConsistent()) {
    throw std::invalid_argument(path + ": positions and tracked flags do not match frames x joints");
  }
  for (std::size_t j = 0; j < joints; ++j) {
    if (std::count(recording.joints.begin(), recording.joints.end(), recording.joints[j]) > 1) {
      throw std::invalid_argument(path + ": joint " + std::string(JointName(recording.joints[j])) + " appears twice");
    }
  }
  // Each tag's label on the row of its nearest frame (ties: the earlier frame).
  std::vector<std::string> row_label(recording.frame_count());
  const std::vector<std::int64_t>& ts = recording.timestamps_us;
  for (const Tag& tag : recording.tags) {
    const std::string label = TagLabel(tag);
    // A tab inside a label is what the readers accept too (tab is the one control byte a
    // text stream may hold); at either end it is trimmed, so it counts as a surrounding space.
    if (label.empty() || Trim(label) != label || std::any_of(label.begin(), label.end(), [](char c) {
          return c == ',' || (static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F;
        })) {
      throw std::invalid_argument(path + ": gesture " + Quoted(label) +
                                  " cannot be written (empty, or holds a comma, a control character other"
                                  " than tab, or surrounding spaces)");
    }
    const auto upper = std::lower_bound(ts.begin(), ts.end(), tag.timestamp_us);
    std::size_t frame = static_cast<std::size_t>(upper - ts.begin());
    // Distances in unsigned arithmetic: two int64 timestamps may lie more than INT64_MAX apart.
    const auto distance = [](std::int64_t from, std::int64_t to) {
      return static_cast<std::uint64_t>(to) - static_cast<std::uint64_t>(from);  // from <= to
    };
    if (frame == ts.size() ||
        (frame > 0 && distance(ts[frame - 1], tag.timestamp_us) <= distance(tag.timestamp_us, ts[frame]))) {
      --frame;
    }
    if (!row_label[frame].empty()) {
      throw std::invalid_argument(path + ": two tags fall on frame " + std::to_string(frame) + " (" +
                                  std::to_string(ts[frame]) + " us); a beckon CSV row holds one");
    }
    row_label[frame] = label;
  }
  std::string out = std::string(kTimestampColumn);
  for (Joint joint : recording.joints) {
    for (char axis : {'x', 'y', 'z'}) out += "," + std::string(JointName(joint)) + "." + axis;
  }
  const bool has_gesture = !recording.tags.empty();
  if (has_gesture) out += "," + std::string(kGestureColumn);
  out += '\n';
  for (std::size_t f = 0; f < recording.frame_count(); ++f) {
    out += std::to_string(ts[f]);
    for (std::size_t j = 0; j < joints; ++j) {
      const Point3& p = recording.position(f, j);
      const bool tracked = recording.is_tracked(f, j);
      for (float v : p) {
        // An untracked joint is written as 0,0,0, so only a tracked one must be plausible.
        if (!std::isfinite(v) || (tracked && std::fabs(v) > kMaxPlausibleMetres)) {
          throw std::invalid_argument(path + ": frame " + std::to_string(f) + " holds a non-finite or implausible position (beyond " +
                                      std::to_string(static_cast<int>(kMaxPlausibleMetres)) + " m)");
        }
      }
      for (float v : p) out += "," + FormatFloat(tracked ? v : 0.0F);
    }
    if (has_gesture) out += "," + row_label[f];
    out += '\n';
  }
  return out;
}

}  // namespace beckon::host
