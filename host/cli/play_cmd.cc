// beckon play: send recordings frame by frame, in real time, as a live sensor bridge would.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "formats/live_io.h"
#include "formats/streams.h"
#include "commands.h"
#include "options.h"

namespace beckon::cli {

namespace {
// The recordings as one: the later ones' clocks continue one 30 Hz period after the previous
// one ends (a sensor's stream has one clock), with the first one's joints.
host::Recording Concatenate(const std::vector<std::string>& files, host::StreamFormat format) {
  host::Recording all;
  for (const std::string& f : files) {
    host::Recording rec = host::ReadRecording(f, format);
    for (const host::Diagnostic& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.ToString().c_str());
    if (rec.frame_count() == 0) continue;
    if (all.joints.empty()) {
      all = rec;
      all.warnings.clear();
      continue;
    }
    if (rec.joints != all.joints) throw std::runtime_error(f + ": its joints differ from " + files.front() + "'s; play them separately");
    const std::int64_t shift = all.timestamps_us.back() + 33333 - rec.timestamps_us.front();
    for (std::int64_t t : rec.timestamps_us) all.timestamps_us.push_back(t + shift);
    all.positions.insert(all.positions.end(), rec.positions.begin(), rec.positions.end());
    all.tracked.insert(all.tracked.end(), rec.tracked.begin(), rec.tracked.end());
    for (host::Tag tag : rec.tags) {
      tag.timestamp_us += shift;
      all.tags.push_back(tag);
    }
  }
  if (all.frame_count() == 0) throw std::runtime_error("nothing to play: no frames");
  return all;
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
      "after the other. --to tcp://... connects to a listening `beckon spot --stream` or `teach --stream`.\n\n"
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
    const host::Recording all = Concatenate(args->files, *host::ParseStreamFormat(args->format));
    // The beckon-CSV writer is the one definition of the wire format: write, then send its lines.
    char tmpl[] = "/tmp/beckon-play-XXXXXX";
    const int fd = ::mkstemp(tmpl);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file");
    ::close(fd);
    std::vector<std::string> lines;
    try {
      host::WriteBeckonCsv(all, tmpl);
      std::ifstream in(tmpl);
      for (std::string line; std::getline(in, line);) lines.push_back(line);
    } catch (...) {
      std::filesystem::remove(tmpl);
      throw;
    }
    std::filesystem::remove(tmpl);
    host::LineSink sink(to, std::chrono::milliseconds(10000));
    std::fprintf(stderr, "playing %zu frames (%.1f s) to %s%s\n", all.frame_count(),
                 static_cast<double>(all.timestamps_us.back() - all.timestamps_us.front()) / 1e6, args->to.c_str(),
                 args->speed > 0.0 ? "" : " as fast as possible");
    const auto start = std::chrono::steady_clock::now();
    if (!sink.Write(lines.front() + "\n")) throw std::runtime_error(args->to + ": the receiver went away");
    for (std::size_t k = 0; k + 1 < lines.size() && k < all.frame_count(); ++k) {
      if (args->speed > 0.0) {
        const double due_s = static_cast<double>(all.timestamps_us[k] - all.timestamps_us.front()) / 1e6 / args->speed;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(due_s)));
      }
      if (!sink.Write(lines[k + 1] + "\n")) throw std::runtime_error(args->to + ": the receiver went away after " + std::to_string(k) + " frames");
    }
  });
}

}  // namespace beckon::cli
