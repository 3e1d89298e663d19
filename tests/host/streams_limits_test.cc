// Readers against bad and oversized input (issue 5): garbage bytes, files cut off mid-row in
// every format, an absurdly long line, a sparse 200 MB file, a file past the 1 GiB limit, and
// a long valid recording. Each ends in a ReadError naming file, line and reason, or a
// recording, quickly; nothing crashes.
#include <doctest/doctest.h>

#include "temp_dir.h"
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "formats/streams.h"
#include "beckon/rng.h"

namespace fs = std::filesystem;
using beckon::host::ReadError;
using beckon::host::ReadRecording;
using beckon::host::Recording;
using beckon::host::StreamFormat;

namespace {

using beckon::test::TempDir;

// The ReadError of reading path (fails the test if there is none).
ReadError ErrorOf(const std::string& path, StreamFormat format = StreamFormat::kAuto) {
  try {
    (void)ReadRecording(path, format);
  } catch (const ReadError& e) {
    return e;
  }
  FAIL("no ReadError for ", path);
  return ReadError(path, 0, "");
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string MsrcRow(long long t) {
  std::string row = std::to_string(t);
  for (int j = 0; j < 20; ++j) row += " 0.1" + std::to_string(j) + " 0.2 2.5 1";
  return row;
}

std::string KinectRow(long long ticks) {
  std::string row = std::to_string(ticks) + ",";
  for (int j = 0; j < 25; ++j) row += "0.1,0.2,2.5,2,";
  return row;
}

}  // namespace

TEST_CASE("streams limits: random garbage is refused as binary, at the first control byte") {
  const TempDir dir;
  beckon::Rng rng(77);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes(4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng.Below(256));
    const std::string path = dir.Write("garbage.bin", bytes);
    const ReadError e = ErrorOf(path);
    INFO(e.what());
    const bool explained = e.reason().find("binary data") != std::string::npos ||
                           e.reason().find("UTF-16") != std::string::npos;
    CHECK(explained);
    CHECK(e.line() >= 1);
  }
  // Printable garbage is an unknown format, not a crash.
  CHECK(ErrorOf(dir.Write("words.csv", "lorem ipsum, dolor\nsit amet\n")).reason().find("unknown format") == 0);
}

TEST_CASE("streams limits: a file cut off in the middle of a row names that row") {
  const TempDir dir;
  const std::string msrc = MsrcRow(1000000) + "\n" + MsrcRow(1033333) + "\n" + MsrcRow(1066666);
  const ReadError m = ErrorOf(dir.Write("cut.csv", msrc.substr(0, msrc.size() - 40)));
  CHECK(m.line() == 3);
  CHECK(m.reason().find("expected 81 space separated numbers") == 0);
  const std::string mid_number = msrc.substr(0, msrc.rfind("2.5") + 2);  // "... 2." at the end
  const ReadError n = ErrorOf(dir.Write("cut2.csv", mid_number));
  CHECK(n.line() == 3);

  const std::string kinect = KinectRow(10000000) + "\n" + KinectRow(10333333) + "\n" + KinectRow(10666666);
  const ReadError k = ErrorOf(dir.Write("cut.k2", kinect.substr(0, kinect.size() - 30)));
  CHECK(k.line() == 3);
  CHECK(k.reason().find("expected 101 comma separated values") == 0);

  const std::string beckon = "timestamp_us,HEAD.x,HEAD.y,HEAD.z\n0,1,2,3\n33333,1,2,3\n66667,1,2";
  const ReadError b = ErrorOf(dir.Write("cut.bk", beckon));
  CHECK(b.line() == 4);
  CHECK(b.reason().find("expected 4 comma separated fields") == 0);
  // Cut inside the header.
  const ReadError h = ErrorOf(dir.Write("cut.h", "timestamp_us,HEAD.x,HEA"));
  CHECK(h.line() == 1);
}

TEST_CASE("streams limits: an absurdly long line is refused at once") {
  const TempDir dir;
  std::string line = "timestamp_us";
  while (line.size() < (3U << 20)) line += ",HEAD.x";
  const ReadError e = ErrorOf(dir.Write("long.csv", line + "\n0,1\n"));
  CHECK(e.line() == 1);
  CHECK(e.reason().find("line is longer than 1048576 bytes (1 MiB); this is not a joint stream") == 0);
  // The same for a long run of digits and spaces (MSRC-12 style) after valid rows.
  std::string numbers = MsrcRow(0) + "\n" + MsrcRow(33333) + "\n";
  numbers.append(2U << 20, '7');
  const ReadError m = ErrorOf(dir.Write("digits.csv", numbers));
  CHECK(m.line() == 3);
  CHECK(m.reason().find("line is longer than") == 0);
}

TEST_CASE("streams limits: a sparse 200 MB file and a file past 1 GiB fail fast with a clear reason") {
  const TempDir dir;
  const std::string sparse = dir.Path("sparse.csv");
  {
    std::ofstream(sparse) << "";
  }
  fs::resize_file(sparse, 200U << 20);  // 200 MB of holes: zero bytes
  const ReadError z = ErrorOf(sparse);
  CHECK(z.line() == 1);
  CHECK(z.reason().find("binary data: control byte 0x00 at column 1") == 0);

  const std::string huge = dir.Path("huge.csv");
  {
    std::ofstream(huge) << MsrcRow(0) << "\n";
  }
  fs::resize_file(huge, (1ULL << 30) + 1);
  const ReadError big = ErrorOf(huge);
  CHECK(big.line() == 0);
  CHECK(big.reason() == "file is 1073741825 bytes; a recording may have at most 1073741824 (1 GiB): split it");
}

TEST_CASE("streams limits: a long valid recording (200 MB, 650k frames) reads completely" *
          doctest::test_suite("slow")) {
  const TempDir dir;
  const std::string path = dir.Path("long.csv");
  std::size_t rows = 0;
  {
    std::ofstream out(path, std::ios::binary);
    long long t = 1000000;
    std::size_t bytes = 0;
    while (bytes < (200U << 20)) {
      const std::string row = MsrcRow(t) + "\r\n";
      out << row;
      bytes += row.size();
      t += 33333;
      ++rows;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const Recording rec = ReadRecording(path);
  MESSAGE("read ", fs::file_size(path) >> 20, " MB, ", rec.frame_count(), " frames in ", Seconds(start), " s");
  CHECK(rec.frame_count() == rows);
  CHECK(rec.joint_count() == 20);
}

TEST_CASE("streams limits: a device, a FIFO without a writer and a folder are refused at once, unread (issue 24)") {
  const TempDir dir;
  const std::string fifo = dir.Path("live.csv");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  struct Case {
    std::string path;
    const char* kind;
  };
  for (const Case& c : {Case{"/dev/zero", "is a device"}, Case{"/dev/urandom", "is a device"}, Case{fifo, "is a FIFO"},
                        Case{dir.path().string(), "is a directory"}}) {
    CAPTURE(c.path);
    const auto start = std::chrono::steady_clock::now();
    const ReadError e = ErrorOf(c.path);
    CHECK(Seconds(start) < 1.0);
    CHECK(e.file() == c.path);
    CHECK(e.line() == 0);
    CHECK(e.reason().find(c.kind) != std::string::npos);
  }
  CHECK(ErrorOf("/dev/zero").reason() == "is a device, not a regular file: a recording must be a file (copy it to one)");
}
