// The CLI as a careful user tries it (issue 12, items 10-21): implausible and unusable input is
// named with file, line and reason; several files follow one policy; long runs show progress;
// bad paths and options fail before the work, with one usage exit code and a hint; a model's
// settings are named in option terms; a rerun leaves no stale plots; small kNN memories warn.
#include <doctest/doctest.h>

#include <cairo.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "experiments/experiment.h"
#include "experiments/progress.h"
#include "formats/streams.h"
#include "run_cli.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using beckon::test::TempDir;

namespace {

using Result = beckon::test::CliResult;

Result Run(const std::string& args, const TempDir& dir) { return beckon::test::RunCli(args, dir); }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const std::string kTake = std::string(BECKON_SOURCE_DIR) + "/host/data/kinect2-laban/Ges04_comehere.csv";

/// A beckon CSV of both hands, 200 frames at 30 Hz, the right hand moving along x (the active
/// one): `x_of_frame_50` replaces the right hand's x on frame 50 (line 52); `tag` adds a
/// gesture column with that label on frame 100; `tracked` false makes every joint untracked.
std::string BeckonCsv(const std::string& x_of_frame_50 = "", const std::string& tag = "", bool tracked = true) {
  std::string csv = std::string("timestamp_us,HAND_RIGHT.x,HAND_RIGHT.y,HAND_RIGHT.z,HAND_LEFT.x,HAND_LEFT.y,HAND_LEFT.z") +
                    (tag.empty() ? "" : ",gesture") + "\n";
  for (int f = 0; f < 200; ++f) {
    const std::string x = f == 50 && !x_of_frame_50.empty() ? x_of_frame_50 : std::to_string(0.1 + 0.002 * f);
    csv += std::to_string(f * 33333) + "," + (tracked ? x + ",0.2,2.0,-0.3,0.2,2.0" : "0,0,0,0,0,0");
    if (!tag.empty()) csv += f == 100 ? "," + tag : ",";
    csv += "\n";
  }
  return csv;
}

}  // namespace

TEST_CASE("bad input: an implausible coordinate is refused with file, line and field, in replay and experiment") {
  const TempDir dir;
  const std::string bad = dir.Write("far.csv", BeckonCsv("1e30"));
  const Result replay = Run("replay " + bad, dir);
  CHECK(replay.status == 1);
  CHECK(replay.err.find("far.csv:52: field 2 (HAND_RIGHT.x) is not a plausible position: '1e30'") != std::string::npos);
  CHECK(replay.out.find("Ges") == std::string::npos);  // no decision printed from it
  const Result experiment = Run("experiment --runs 1 --epochs 1 --out " + dir.Path("o") + " --data " + bad, dir);
  CHECK(experiment.status == 1);
  CHECK(experiment.err.find("far.csv:52: field 2 (HAND_RIGHT.x) is not a plausible position") != std::string::npos);
  // The limit is the engine's own, so a value the reader passes is never dropped by the engine.
  CHECK(beckon::host::kMaxPlausibleMetres == beckon::EngineConfig{}.max_abs_coordinate_m);
}

TEST_CASE("bad input: no usable window names the file and the reason, and unknown labels point at --gestures") {
  const TempDir dir;
  const std::string untracked = dir.Write("untracked.csv", BeckonCsv("", "", false));
  const Result r = Run("replay " + untracked, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("no accepted window in the given files to compute scaling ranges from; " + untracked) != std::string::npos);
  CHECK(r.err.find("rejected") != std::string::npos);

  const std::string unknown = dir.Write("chalearn.csv", BeckonCsv("", "vieniqui"));
  const Result e = Run("experiment --runs 1 --epochs 1 --out " + dir.Path("o") + " --data " + unknown, dir);
  CHECK(e.status == 1);
  CHECK(e.err.find("labels the gesture map does not know: vieniqui (1)") != std::string::npos);
  CHECK(e.err.find("--gestures") != std::string::npos);
}

TEST_CASE("several files: an unreadable one is reported and skipped, in replay as in experiment") {
  const TempDir dir;
  const std::string bad = dir.Write("bad.csv", BeckonCsv("nan"));
  const Result r = Run("replay " + bad + " " + kTake, dir);
  CHECK(r.status == 0);
  CHECK(r.err.find("skipped: " + bad + ":52: field 2 (HAND_RIGHT.x) is not finite") != std::string::npos);
  CHECK(r.out.find("Ges04_comehere.csv") != std::string::npos);  // the good file's decision
  const Result none = Run("replay " + bad, dir);
  CHECK(none.status == 1);
  CHECK(none.err.find("none of the 1 file(s) could be read") != std::string::npos);
}

TEST_CASE("progress: a bar on a terminal, one plain line per tenth otherwise") {
  const TempDir dir;
  const std::string path = dir.Path("progress.txt");
  {
    FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    beckon::host::ProgressBar bar("learning", "runs", f, false);
    for (std::size_t done = 0; done <= 100; ++done) bar.Update(done, 100);
    bar.Finish();
    std::fclose(f);
  }
  const std::string log = Slurp(path);
  std::vector<std::string> lines;
  for (std::size_t at = 0, nl; (nl = log.find('\n', at)) != std::string::npos; at = nl + 1) lines.push_back(log.substr(at, nl - at));
  REQUIRE(lines.size() == 12);  // 0, the first run (its ETA), then 10 % ... 100 %
  CHECK(lines[0] == "learning: 0/100 runs (0 %), 0 s elapsed, ETA unknown");
  CHECK(lines[1].find("learning: 1/100 runs (1 %)") == 0);
  CHECK(lines[1].find("ETA ") != std::string::npos);
  CHECK(lines[11].find("learning: 100/100 runs (100 %)") == 0);
  CHECK(lines[11].find(", done") != std::string::npos);
  CHECK(log.find('\r') == std::string::npos);
  CHECK(beckon::host::ProgressBar::Duration(3725) == "1 h 02 min");
  CHECK(beckon::host::ProgressBar::Duration(200000) == "2.3 days");
  // The demo logs its progress when stderr is not a terminal.
  const Result demo = Run("demo --runs 2 --epochs 2 --threads 1 --out " + dir.Path("demo"), dir);
  CHECK(demo.status == 0);
  CHECK(demo.err.find("learning: 12/12 runs (100 %)") != std::string::npos);
}

TEST_CASE("fail fast: --out and --model are checked before the computation, and --threads is bounded") {
  const TempDir dir;
  Result r = Run("demo --runs 1 --epochs 1 --out /proc/beckon-no/x", dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--out /proc/beckon-no/x: cannot create the folder") != std::string::npos);
  CHECK(r.out.empty());  // nothing was computed
  r = Run("replay --model " + dir.Path("nodir/x.bkm") + " " + kTake, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("nodir: the folder is not there") != std::string::npos);
  CHECK(r.err.find(".tmp") == std::string::npos);
  CHECK(r.out.empty());  // no decision was replayed
  r = Run("experiment --runs 1 --epochs 1 --out " + dir.Path("o") + " --model " + dir.Path("nodir/m.bkm"), dir);
  CHECK(r.status == 1);
  CHECK(r.out.empty());
  for (const char* threads : {"1000", "-1"}) {
    CAPTURE(threads);
    r = Run(std::string("demo --threads ") + threads, dir);
    CHECK(r.status == 2);
    CHECK(r.err.find("--threads") != std::string::npos);
  }
}

TEST_CASE("usage: --version, one exit code for usage errors, and did-you-mean") {
  const TempDir dir;
  Result r = Run("--version", dir);
  CHECK(r.status == 0);
  CHECK(r.out.find("beckon 0.") == 0);
  struct Case {
    const char* args;
    const char* hint;
  };
  for (const Case& c : {Case{"demo --run 5", "did you mean --runs"}, Case{"experiment --epoch 3", "did you mean --epochs"},
                        Case{"dmeo", "did you mean demo"}, Case{"demo --runs 0", ""}, Case{"experiment --epochs x", ""},
                        Case{"replay", ""}, Case{"demo --frobnicate", ""}}) {
    CAPTURE(c.args);
    r = Run(c.args, dir);
    CAPTURE(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.hint) != std::string::npos);
  }
}

TEST_CASE("model settings in option terms: explicit contradictions refused, others taken from the model, and --no-save") {
  const TempDir dir;
  const std::string model = dir.Path("m.bkm");
  REQUIRE(Run("experiment --runs 1 --epochs 2 --learners gng --out " + dir.Path("x") + " --model " + model, dir).status == 0);
  const std::string before = Slurp(model);
  Result r = Run("replay --model " + model + " --radius small --delta-max-deg 10 " + kTake, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--radius large (model) vs small (options)") != std::string::npos);
  CHECK(r.err.find("--delta-max-deg 40 (model) vs 10 (options)") != std::string::npos);
  r = Run("replay --model " + model + " --no-save " + kTake, dir);
  CHECK(r.status == 0);
  CHECK(Slurp(model) == before);  // evaluated, not saved
  CHECK(r.err.find("saved model") == std::string::npos);
}

TEST_CASE("experiment: a small kNN memory warns, and a rerun removes the plots it no longer writes") {
  beckon::host::Dataset small;
  for (int g = 0; g < 3; ++g) {
    for (int i = 0; i < 2; ++i) {
      beckon::host::Sample s;
      s.type = static_cast<beckon::Gesture>(g);
      small.samples.push_back(s);
    }
  }
  const std::vector<std::string> warnings = beckon::host::ExperimentWarnings(small, beckon::host::ExperimentOptions{});
  REQUIRE(warnings.size() == 1);  // memory 3 (40 % of 2, per gesture): k = 5 only
  CHECK(warnings[0].find("kNN k=5: the kNN memory holds only 3 samples") == 0);

  const TempDir dir;
  const std::string out = dir.Path("out");
  fs::create_directories(out);
  std::ofstream(out + "/trajectories_gng_large.png") << "stale";
  std::ofstream(out + "/notes.txt") << "mine";
  beckon::host::ExperimentOptions opt;
  opt.runs = 1;
  opt.epochs = 26;  // two trajectory snapshots (epochs 5 and 25)
  opt.learners = {beckon::host::LearnerSpec{beckon::host::LearnerKind::kKnn, beckon::Radius::kLarge}};
  const beckon::host::Dataset ideal =
      beckon::host::MakeIdeal(beckon::host::LoadRecorded(beckon::host::BundledLabanDir(), {}), {}, 1);
  std::vector<std::string> removed;
  (void)beckon::host::WriteExperiment(beckon::host::RunExperiment(ideal, opt), out, &removed);
  CHECK_FALSE(fs::exists(out + "/trajectories_gng_large.png"));
  CHECK(fs::exists(out + "/trajectories_knn_k5.png"));
  CHECK(fs::exists(out + "/notes.txt"));
  REQUIRE(removed.size() == 1);
  CHECK(removed[0] == out + "/trajectories_gng_large.png");

  // Fig. 10: the earlier snapshot is drawn in a colour of its own (amber), not a near-white
  // shade of the last one.
  cairo_surface_t* png = cairo_image_surface_create_from_png((out + "/trajectories_knn_k5.png").c_str());
  REQUIRE(cairo_surface_status(png) == CAIRO_STATUS_SUCCESS);
  const unsigned char* data = cairo_image_surface_get_data(png);
  const int stride = cairo_image_surface_get_stride(png);
  std::size_t amber = 0;
  for (int y = 0; y < cairo_image_surface_get_height(png); ++y) {
    for (int x = 0; x < cairo_image_surface_get_width(png); ++x) {
      std::uint32_t px = 0;
      std::memcpy(&px, data + y * stride + 4 * x, 4);
      const int r = static_cast<int>((px >> 16) & 0xFF), g = static_cast<int>((px >> 8) & 0xFF), b = static_cast<int>(px & 0xFF);
      if (std::abs(r - 255) < 12 && std::abs(g - 214) < 12 && std::abs(b - 102) < 12) ++amber;
    }
  }
  cairo_surface_destroy(png);
  CHECK(amber > 20);
}

TEST_CASE("plots: a figure names the dataset's folder, not the machine's path") {
  CHECK(beckon::host::DatasetDisplayName("/work/shared/data/msrc12") == "msrc12");
  CHECK(beckon::host::DatasetDisplayName("ideal:/work/shared/data/msrc12/") == "ideal:msrc12");
  CHECK(beckon::host::DatasetDisplayName("ideal") == "ideal");
}

TEST_CASE("teach treats a model's settings like replay: an explicit contradiction is refused before serving") {
  const TempDir dir;
  const std::string model = dir.Path("m.bkm");
  REQUIRE(Run("experiment --runs 1 --epochs 2 --learners gng --out " + dir.Path("x") + " --model " + model, dir).status == 0);
  const Result r = Run("teach --port 0 --pretrain-epochs 0 --model " + model + " --radius small", dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--radius large (model) vs small (options)") != std::string::npos);
  CHECK(r.out.find("serving") == std::string::npos);
}

TEST_CASE("fail fast: a huge run says how long it will take before it starts") {
  beckon::host::Dataset ideal_sized;
  ideal_sized.samples.resize(750);
  beckon::host::ExperimentOptions opt;
  CHECK(beckon::host::WorkEstimate(ideal_sized, opt).empty());  // the demo: 25 s
  opt.runs = 100000;
  opt.epochs = 100000;
  const std::string note = beckon::host::WorkEstimate(ideal_sized, opt);
  CHECK(note.find("100000 runs x 6 learners x 100000 epochs is 2.7e+13 decisions: roughly") == 0);
  CHECK(note.find("days") != std::string::npos);
}

// --- issue 24 -------------------------------------------------------------------------------

namespace {

/// `beckon ARGS` (no shell), its exit status, the seconds it took and its peak resident memory.
struct Measured {
  int status = -1;
  double seconds = 0.0;
  double max_rss_mb = 0.0;
};

Measured RunMeasured(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string cli = BECKON_CLI;
  argv.push_back(cli.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  Measured m;
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  m.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // KiB on Linux
  return m;
}

}  // namespace

TEST_CASE("replay --model through a dangling link creates nothing, a link to a file is not written through (issue 24)") {
  const TempDir dir;
  const std::string link = dir.Path("robot.bkmi");
  fs::create_symlink(dir.Path("elsewhere/planted.bkmi"), link);
  Result r = Run("replay --model " + link + " " + kTake, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find(link + ": is a symbolic link") != std::string::npos);
  CHECK(r.out.empty());
  CHECK_FALSE(fs::exists(dir.Path("elsewhere")));
  fs::create_directory(dir.Path("elsewhere"));
  r = Run("replay --model " + link + " " + kTake, dir);
  CHECK(r.status == 1);
  CHECK_FALSE(fs::exists(dir.Path("elsewhere/planted.bkmi")));
  CHECK_FALSE(fs::exists(dir.Path("elsewhere/planted.bkmi.tmp")));
}

TEST_CASE("experiment --model refuses to overwrite a file that is not a model image, unless --force (issue 24)") {
  const TempDir dir;
  const std::string notes = dir.Write("notes.txt", "my notes: do not lose\n");
  const std::string run = "experiment --runs 1 --epochs 1 --learners gng --out " + dir.Path("o") + " --model ";
  Result r = Run(run + notes, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("--model " + notes + ": the file exists and is not a beckon model image") != std::string::npos);
  CHECK(r.err.find("--force") != std::string::npos);
  CHECK(r.out.empty());  // refused before the work
  CHECK(Slurp(notes) == "my notes: do not lose\n");
  // A model image is replaced as before; an empty file is nothing to lose.
  const std::string model = dir.Path("m.bkmi");
  REQUIRE(Run(run + model, dir).status == 0);
  CHECK(Slurp(model).rfind("BKMI", 0) == 0);
  CHECK(Run(run + model, dir).status == 0);
  const std::string empty = dir.Write("empty.bkmi", "");
  CHECK(Run(run + empty, dir).status == 0);
  CHECK(Slurp(empty).rfind("BKMI", 0) == 0);
  // --force: the user said so.
  r = Run(run + notes + " --force", dir);
  CHECK(r.status == 0);
  CHECK(Slurp(notes).rfind("BKMI", 0) == 0);
}

TEST_CASE("replay refuses /dev/zero, /dev/urandom and a FIFO at once, in little memory (issue 24)") {
  const TempDir dir;
  const std::string fifo = dir.Path("take.csv");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  // What the binary needs to refuse anything at all (an unknown format, one short line): under
  // ASan alone that is about 75 MB, so the bound is on what the input adds to it.
  const std::string tiny = dir.Write("tiny.csv", "not a recording\n");
  const Measured baseline = RunMeasured({"replay", tiny});
  REQUIRE(baseline.status == 1);
  MESSAGE("replay of a one-line bad file: " << baseline.seconds << " s, peak RSS " << baseline.max_rss_mb << " MB");
  for (const std::string& input : {std::string("/dev/zero"), std::string("/dev/urandom"), fifo}) {
    CAPTURE(input);
    const Measured m = RunMeasured({"replay", input});
    MESSAGE("replay " << input << ": exit " << m.status << " after " << m.seconds << " s, peak RSS " << m.max_rss_mb << " MB");
    CHECK(m.status == 1);
    // Under 1 s beyond the refusal of a one-line file (which alone takes about 0.3 s, more
    // than 1 s on a loaded machine under ASan); before: 23 s and 2.4 GB for /dev/zero here,
    // and a FIFO blocked for ever.
    CHECK(m.seconds < baseline.seconds + 1.0);
    CHECK(m.max_rss_mb < baseline.max_rss_mb + 10.0);
#if !defined(__SANITIZE_ADDRESS__)
    CHECK(m.max_rss_mb < 50.0);
#endif
  }
  const Result r = Run("replay /dev/zero", dir);
  CHECK(r.err.find("/dev/zero: is a device, not a regular file") != std::string::npos);
  const Result f = Run("replay " + fifo, dir);
  CHECK(f.err.find(fifo + ": is a FIFO, not a regular file") != std::string::npos);
}

TEST_CASE("bad recordings are named with the reason: all untracked, skipped training files, untagged (issue 24)") {
  BECKON_NEEDS_SHARED("msrc12");  // a real take's frames and tags
  const TempDir dir;
  const std::string msrc = std::string(BECKON_SHARED_DATA_DIR) + "/msrc12/P1_1_11_p06";
  const std::string tags = Slurp(msrc + ".tagstream");
  REQUIRE_FALSE(tags.empty());
  // all_untracked.csv: the frames of a real take with every joint at 0 0 0 (untracked), and its tags.
  std::string untracked;
  {
    std::ifstream in(msrc + ".csv");
    std::string line;
    while (std::getline(in, line)) {
      untracked += line.substr(0, line.find(' '));
      for (int i = 0; i < 80; ++i) untracked += " 0";
      untracked += "\n";
    }
  }
  fs::create_directory(dir.Path("train"));
  const std::string all_untracked = dir.Write("train/all_untracked.csv", untracked);
  (void)dir.Write("train/all_untracked.tagstream", tags);
  const std::string bad = dir.Write("train/bad.csv", "not a recording\n");

  // replay names the recording, not only its .tagstream.
  Result r = Run("replay " + all_untracked, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find(all_untracked + ": tag \"G11") != std::string::npos);
  CHECK(r.err.find("all_untracked.tagstream:2)") != std::string::npos);

  // spot --train: the skipped file is named, and with nothing usable the reason is given.
  r = Run("spot --train " + dir.Path("train") + " --pretrain-epochs 2 " + all_untracked, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("bad.csv") != std::string::npos);
  CHECK(r.err.find("no spotted gesture windows to pretrain on: no frame of the 1 readable file(s) is usable") !=
        std::string::npos);
  CHECK(r.err.find("1 file(s) skipped (first: " + bad) != std::string::npos);
  fs::copy_file(msrc + ".csv", dir.Path("train/take.csv"));
  (void)dir.Write("train/take.tagstream", tags);
  const std::string model = dir.Path("spot.bkmi");
  r = Run("spot --train " + dir.Path("train") + " --pretrain-epochs 2 --model " + model + " " + msrc + ".csv", dir);
  REQUIRE(r.status == 0);
  CHECK(r.err.find(bad + ":1: unknown format") != std::string::npos);  // skipped, and said so
  CHECK(r.err.find("(file skipped)") != std::string::npos);

  // spot on an all-untracked take: a warning and a failure, not a silent success.
  r = Run("spot --model " + model + " --no-save " + all_untracked, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find(all_untracked + ": none of its") != std::string::npos);
  CHECK(r.err.find("frames is usable") != std::string::npos);

  // An untagged MSRC-12 recording: the reason, in replay and in replay --model.
  fs::copy_file(msrc + ".csv", dir.Path("untagged.csv"));
  const std::string untagged = dir.Path("untagged.csv");
  r = Run("replay " + untagged, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find(untagged + ": no window: an MSRC-12 recording is cut at its tags, and it has no tagstream beside it") !=
        std::string::npos);
  r = Run("replay --model " + model + " --no-save " + untagged, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("skipped: " + untagged + ": no window: an MSRC-12 recording is cut at its tags") != std::string::npos);
  CHECK(r.err.find("no decision in the given file(s)") != std::string::npos);
}
