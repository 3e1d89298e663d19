// beckon play: send recordings frame by frame, in real time, as a live sensor bridge would.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "formats/live_io.h"
#include "formats/streams.h"
#include "commands.h"
#include "options.h"

namespace beckon::cli {

namespace {
// What `play` sends: each file's beckon-CSV lines (the writer is the one definition of the wire
// format), its header first, so that the receiver starts a new segment at each file and no
// gesture is spotted across two recordings (issue 22). The later files' clocks continue one
// 30 Hz period after the previous one ends (a sensor's stream has one clock).
struct Wire {
  std::vector<std::string> lines;
  std::vector<std::int64_t> due_us;  ///< per line: its frame's time (a header: the next frame's)
  std::size_t frames = 0;
  std::size_t files = 0;
};

Wire WireOf(const std::vector<std::string>& files, host::StreamFormat format) {
  Wire wire;
  std::optional<std::int64_t> end_us;
  for (const std::string& f : files) {
    host::Recording rec;
    try {
      rec = host::ReadRecording(f, format);
    } catch (const host::ReadError& e) {  // as replay and spot: said, and the others played
      std::fprintf(stderr, "skipped: %s (file skipped)\n", e.what());
      continue;
    }
    for (const host::Diagnostic& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.ToString().c_str());
    if (rec.frame_count() == 0) continue;
    if (end_us) {
      const std::int64_t shift = *end_us + 33333 - rec.timestamps_us.front();
      for (std::int64_t& t : rec.timestamps_us) t += shift;
      for (host::Tag& tag : rec.tags) tag.timestamp_us += shift;
    }
    const std::string text = host::BeckonCsvText(rec, f);
    std::size_t start = 0;
    std::size_t row = 0;
    for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', start)) {
      wire.lines.push_back(text.substr(start, nl - start));
      wire.due_us.push_back(rec.timestamps_us[row == 0 ? 0 : row - 1]);
      ++row;
      start = nl + 1;
    }
    wire.frames += rec.frame_count();
    ++wire.files;
    end_us = rec.timestamps_us.back();
  }
  if (wire.frames == 0) throw std::runtime_error("nothing to play: no frames");
  return wire;
}
}  // namespace

void AddPlay(CLI::App& app) {
  struct Args {
    std::vector<std::string> files;
    std::string to;
    double speed = 1.0;
    std::string format = "auto";
    bool allow_remote = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "play",
      "Send recordings as a live sensor bridge would: one beckon-CSV line per frame (the wire format of\n"
      "docs/formats.md: a header line, then timestamp_us and every joint; tags in the gesture column),\n"
      "each frame when its timestamp comes, real time by default. Several files play as one stream, one\n"
      "after the other on one clock, each after its own header line: the receiver starts a new segment\n"
      "there, so no gesture is spotted across two recordings. A file no reader reads is skipped and said.\n"
      "--to tcp://... connects to a listening `beckon spot --stream` or `teach --stream`.\n\n"
      "Example:  beckon play ../shared/data/msrc12/P1_1_3_p06.csv --to - | beckon spot --train DIR --stream -\n"
      "          beckon play take.csv --to tcp://127.0.0.1:7070 --speed 4");
  cmd->add_option("files", args->files, "recordings (MSRC-12 .csv, Kinect v2 CSV, beckon CSV)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--to", args->to, "'-' (stdout) or tcp://127.0.0.1:PORT")->required();
  cmd->add_option("--speed", args->speed, "playback speed: 1 real time, 4 four times faster, 0 as fast as possible")
      ->check(CLI::Range(0.0, 1000.0))->capture_default_str();
  cmd->add_option("--format", args->format, "stream format of the files")
      ->check(CLI::IsMember({"auto", "msrc12", "kinect2", "beckon-csv"}))->capture_default_str();
  cmd->add_flag("--allow-remote", args->allow_remote, "allow a TCP address other than 127.0.0.1");
  cmd->callback([args] {
    const host::Endpoint to = host::ParseEndpoint(args->to, false, args->allow_remote);
    const Wire wire = WireOf(args->files, *host::ParseStreamFormat(args->format));
    host::LineSink sink(to, std::chrono::milliseconds(10000));
    const std::int64_t first_us = wire.due_us.front();
    std::fprintf(stderr, "playing %zu frames (%.1f s) of %zu file(s) to %s%s\n", wire.frames,
                 static_cast<double>(wire.due_us.back() - first_us) / 1e6, wire.files, args->to.c_str(),
                 args->speed > 0.0 ? "" : " as fast as possible");
    const auto start = std::chrono::steady_clock::now();
    std::size_t sent = 0;
    for (std::size_t k = 0; k < wire.lines.size(); ++k) {
      if (args->speed > 0.0) {
        const double due_s = static_cast<double>(wire.due_us[k] - first_us) / 1e6 / args->speed;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(due_s)));
      }
      if (!sink.Write(wire.lines[k] + "\n")) {
        throw std::runtime_error(args->to + ": the receiver went away" + (sent > 0 ? " after " + std::to_string(sent) + " frames" : ""));
      }
      if (wire.lines[k].rfind("timestamp_us", 0) != 0) ++sent;
    }
  });
}

}  // namespace beckon::cli
