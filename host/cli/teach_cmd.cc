// beckon teach: the human teacher -- a local web page (or, with --tty, the terminal) with the
// turtle, the three gestures and good / bad / done.
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/experiment.h"
#include "live/live.h"
#include "formats/live_io.h"
#include "experiments/plot.h"
#include "people/growing_vocabulary.h"
#include "people/simulated_teacher.h"
#include "formats/model_file.h"
#include "teach/teach.h"
#include "beckon/model_image.h"
#include "commands.h"
#include "config_text.h"
#include "live_options.h"
#include "options.h"

namespace beckon::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void OnStopSignal(int /*signal*/) { g_stop = 1; }

/// SIGINT / SIGTERM end the serving loop (no SA_RESTART: a blocking poll returns EINTR).
void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

/// Raw-ish keyboard input for the life of the object: no line buffering, no echo; signals stay.
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    std::fputs("\x1b[?1049h\x1b[?25l", stdout);  // alternate screen, hide the cursor
    std::fflush(stdout);
  }
  ~RawTerminal() {
    std::fputs("\x1b[?25h\x1b[?1049l", stdout);
    std::fflush(stdout);
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  termios saved_{};
  bool active_ = false;
};

int TerminalWidth() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

std::string Describe(const nlohmann::json& perf) {
  const nlohmann::json& d = perf["decision"];
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s -> node %d (%s): action (%.2f, %.2f, %.0f deg). Was it right? g / b / d",
                perf["title"].get<std::string>().c_str(), d["node"].get<int>(), d["branch"].get<std::string>().c_str(),
                d["action"]["x"].get<double>(), d["action"]["y"].get<double>(),
                d["action"]["theta"].get<double>() * 180.0 / 3.14159265358979323846);
  return buf;
}

void RunTty(host::TeachSession& session) {
  if (!isatty(STDIN_FILENO)) throw std::runtime_error("--tty needs a terminal on standard input");
  RawTerminal terminal;
  std::string message = session.start_note() + ". Press 1, 2 or 3 to perform a gesture.";
  std::uint64_t drawn_revision = 0;
  std::string drawn_message;
  int drawn_width = 0;
  bool quit = false;
  while (!quit && g_stop == 0) {
    const int width = TerminalWidth();
    if (session.revision() != drawn_revision || message != drawn_message || width != drawn_width) {
      drawn_revision = session.revision();
      drawn_message = message;
      drawn_width = width;
      std::string screen = host::RenderTty(session.State(), width, message);
      std::string out = "\x1b[H";
      std::size_t start = 0;
      while (start < screen.size()) {
        const std::size_t end = screen.find('\n', start);
        out += screen.substr(start, end - start) + "\x1b[K\n";
        start = end == std::string::npos ? screen.size() : end + 1;
      }
      out += "\x1b[J";
      std::fputs(out.c_str(), stdout);
      std::fflush(stdout);
    }
    pollfd pfd{STDIN_FILENO, POLLIN, 0};
    const int ready = poll(&pfd, 1, 100);
    if (ready <= 0) continue;  // timeout, or EINTR from a signal
    char key = 0;
    if (read(STDIN_FILENO, &key, 1) != 1) {
      quit = true;  // end of input
      continue;
    }
    try {
      switch (key) {
        case '1':
        case '2':
        case '3':
        case '4':
        case '5':
        case '6':
        case '7':
        case '8':
        case '9':
          // A key past the vocabulary's gestures is no gesture: nothing happens.
          if (static_cast<std::size_t>(key - '1') < session.vocabulary().size()) {
            message = Describe(session.Perform(static_cast<Gesture>(key - '1')).Json()["performance"]);
          }
          break;
        case 'g':
        case 'b':
        case 'd': {
          const int r = key == 'g' ? 1 : key == 'b' ? -1 : 0;
          const nlohmann::json out = session.Reward(r).body;
          message = std::string(r == 1 ? "good" : r == -1 ? "bad" : "done") + " -> node " +
                    std::to_string(out["reward"]["node"].get<int>()) +
                    (out["reward"]["trained"].get<bool>() ? " is trained." : ". Perform it again to see what it learned.");
          break;
        }
        case 'u': {
          const nlohmann::json out = session.Undo().body;
          const nlohmann::json& e = out["undone"];
          message = e.is_object() ? std::string("took back ") +
                                        (e["reward"] == 1 ? "good" : e["reward"] == -1 ? "bad" : "done") + " for node " +
                                        std::to_string(e["node"].get<int>()) + ": reward it again (g / b / d)"
                                  : "took back the last reward";
          break;
        }
        case 'a': {
          const bool on = !session.State()["auto"]["on"].get<bool>();
          (void)session.SetAuto(on, std::nullopt);
          message = on ? "the automatic teacher is on (a turns it off)" : "the automatic teacher is off";
          break;
        }
        case 's': {
          const nlohmann::json out = session.Save().body;
          message = "saved " + std::to_string(out["bytes"].get<std::size_t>()) + " bytes to " + out["saved"].get<std::string>();
          break;
        }
        case 'q':
          quit = true;
          break;
        default:
          break;  // other keys (and escape sequences) do nothing
      }
    } catch (const host::TeachError& e) {
      message = e.what();
    }
  }
  (void)session.SetAuto(false, std::nullopt);
}

/// teach --stream: a thread reads the stream into the session until Ctrl-C (it looks at least
/// every --stall-ms) or, for stdin, the stream's end.
class StreamThread {
 public:
  StreamThread(host::TeachSession& session, const std::string& stream, const LiveOptions& o, host::Joint hand) {
    if (stream.empty()) return;
    const host::Endpoint from = host::ParseEndpoint(stream, false, o.allow_remote);
    const bool tcp = from.kind == host::Endpoint::Kind::kTcp;
    source_ = MakeLineSource(from, o);
    host::TeachLiveConfig live;
    live.spotter = MakeSpotterConfig(o);
    live.reject = MakeRejectOptions(o);
    live.source = tcp ? "tcp://127.0.0.1:" + std::to_string(source_->port()) : "stdin";
    live.hand = hand;
    session.EnableLive(live);
    std::printf("beckon teach: spotting gestures in %s (%s)\n", live.source.c_str(), tcp ? "listening" : "reading");
    thread_ = std::thread([this, &session, tcp, o, hand, name = tcp ? "tcp" : "stdin"] {
      host::LineStream lines(name, hand);
      host::Resampler30 resampler;
      host::StreamHooks hooks;
      hooks.frame = [&](const host::TimedFrame& f, const std::vector<host::TimedFrame>& grid) { session.PushLive(f, grid); };
      hooks.connected = [&] { session.LiveConnected(); };
      hooks.status = [&](const std::string& what, const host::LineStream& l, const host::Resampler30& r) { session.LiveStatus(what, l, r); };
      hooks.stop = [] { return g_stop != 0; };
      try {
        host::RunStream(*source_, tcp, o.stall_ms, o.connections, lines, resampler, hooks);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "beckon teach: the stream stopped: %s\n", e.what());
      }
    });
  }
  ~StreamThread() {
    if (thread_.joinable()) thread_.join();
  }
  StreamThread(const StreamThread&) = delete;
  StreamThread& operator=(const StreamThread&) = delete;

 private:
  std::unique_ptr<host::LineSource> source_;
  std::thread thread_;
};

void RunServer(host::TeachSession& session, const std::string& host, int port,
               const std::vector<std::string>& allow_hosts, const std::string& stream, const LiveOptions& live,
               host::Joint hand) {
  host::TeachServer server(session);
  const int bound = server.Bind(host, port);
  for (const std::string& name : allow_hosts) server.AllowHost(name);
  const std::string exposed = server.ExposureWarning();
  if (!exposed.empty()) std::fprintf(stderr, "beckon teach: warning: %s\n", exposed.c_str());
  StreamThread reader(session, stream, live, hand);
  server.Start();
  std::printf("beckon teach: %s\n", session.start_note().c_str());
  const std::string shown = host.empty() ? server.address() : host;  // --host '' binds [::1]
  std::printf("beckon teach: serving http://%s:%d/ - open it in a browser; Ctrl-C stops%s\n",
              shown.find(':') != std::string::npos ? ("[" + shown + "]").c_str() : shown.c_str(), bound,
              session.model_path().empty() ? "" : (" and saves to " + session.model_path()).c_str());
  std::fflush(stdout);
  while (g_stop == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.Stop();
  (void)session.SetAuto(false, std::nullopt);
  std::printf("beckon teach: stopped\n");
}

struct SimulateArgs {
  std::string teacher;  ///< "" = the page; perfect | visible | noisy
  int runs = 100;
  int threads = 0;  ///< 0: one per core
  std::string out = "beckon-out";
  bool json = false;
  bool trace = false;  ///< also write every performance to <out>/teaching_<teacher>.csv
  int max_presses = 2000;
  double tolerance = 0.0;  ///< 0: the teacher's default
  double silence = 0.3;
  double flip = 0.1;
  double lean = 0.1;
  double margin = 0.022;
  std::string people;  ///< "" = one where the data holds two people or more, else all
  std::string order = "interleaved";
  int add_after = 0;  ///< 0: every gesture from the start
};

/// beckon teach --simulate: sessions with a simulated person; a table or one JSON object on
/// stdout, the distribution of presses as a plot in --out.
void RunSimulation(const host::TeachData& data, const host::SessionConfig& config, const SimulateArgs& sim,
                   const std::string& data_name, const std::string& preset, std::uint64_t seed) {
  const int threads = sim.threads > 0 ? sim.threads : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  host::ProgressBar bar(std::string("teaching (") + host::TeacherName(config.teacher.kind) + ")");
  std::vector<host::SessionResult> sessions;
  const auto summary = host::RunTeachingSessions(
      data, config, sim.runs, seed, threads,
      [&](int done) { bar.Update(static_cast<std::size_t>(done), static_cast<std::size_t>(sim.runs)); }, &sessions);
  bar.Finish();

  // The distribution: per gesture, the share of sessions taught within x presses, a step
  // function (an empirical CDF): 0 until the fewest presses, a rise at each session's count,
  // flat in between, held to the widest count shown.
  std::vector<host::Series> series;
  int widest = 0;
  const Vocabulary& vocabulary = data.dataset.vocabulary;
  for (std::size_t g = 0; g < summary.size(); ++g) {
    for (int p : summary[g].presses) {
      if (p < config.max_presses) widest = std::max(widest, p);
    }
  }
  for (std::size_t g = 0; g < summary.size(); ++g) {
    host::Series s;
    s.label = vocabulary.Title(static_cast<Gesture>(g));
    s.color = host::SeriesColor(g);
    const std::vector<int>& p = summary[g].presses;  // sorted
    double share = 0.0;
    s.x.push_back(0.0);
    s.y.push_back(0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] >= config.max_presses) break;  // not taught: the curve stays below 1
      s.x.push_back(p[i]);  // flat to here, then up
      s.y.push_back(share);
      share = static_cast<double>(i + 1) / static_cast<double>(p.size());
      s.x.push_back(p[i]);
      s.y.push_back(share);
    }
    s.x.push_back(widest);
    s.y.push_back(share);
    if (s.x.size() > 2) series.push_back(std::move(s));
  }
  std::filesystem::create_directories(sim.out);
  host::LinePlotOptions plot;
  // The data's own name (not its path: the figure goes into documents).
  const std::string leaf = std::filesystem::path(data_name).filename().string();
  const std::string shown = leaf.empty() ? data_name : leaf;
  plot.title = std::string("Presses until taught: ") + host::TeacherName(config.teacher.kind) + ", " + preset + ", " +
               shown + ", " + std::to_string(sim.runs) + " runs";
  plot.x_label = "presses (good + bad + done)";
  plot.y_label = "share of sessions taught";
  plot.y_range = host::AxisRange{0.0, 1.0};
  const std::string stem = sim.out + "/teaching_" + host::TeacherName(config.teacher.kind);
  const std::vector<std::string> written = host::PlotLines(stem, series, plot);
  std::string trace;
  if (config.trace) {
    trace = stem + ".csv";
    std::ofstream csv(trace, std::ios::binary | std::ios::trunc);
    host::WriteTeachingTrace(csv, sessions, seed, vocabulary);
    csv.flush();
    if (!csv) throw std::runtime_error(trace + ": cannot write the trace");
  } else if (std::filesystem::remove(stem + ".csv")) {  // an earlier run's trace would pass for this one's
    std::fprintf(stderr, "beckon teach: removed %s.csv of an earlier run (this run has no --trace)\n", stem.c_str());
  }

  const LearnerConfig& l = config.engine.learner;
  if (sim.json) {
    nlohmann::json j = {{"teacher", host::TeacherName(config.teacher.kind)},
                        {"data", data_name},
                        {"runs", sim.runs},
                        {"seed", seed},
                        {"rule", RuleName(l.rule)},
                        {"preset", preset},
                        {"tolerance", config.teacher.Tolerance()},
                        {"people", host::PeopleName(config.people)},
                        {"order", host::OrderName(config.order)},
                        {"descriptor", options::Spell(options::kDescriptor, data.dataset.descriptor.kind)},
                        {"max_presses", config.max_presses},
                        {"plots", written}};
    if (!trace.empty()) j["trace"] = trace;
    if (config.add_after > 0) j["add_after"] = config.add_after;
    for (std::size_t g = 0; g < summary.size(); ++g) {
      nlohmann::json& row = j["gestures"][vocabulary.Key(static_cast<Gesture>(g))];
      row = {{"median", summary[g].median}, {"p90", summary[g].p90}, {"taught", summary[g].taught},
             {"after", summary[g].after ? nlohmann::json(*summary[g].after) : nlohmann::json(nullptr)}};
      if (g < static_cast<std::size_t>(config.add_after)) {
        row["after_before_additions"] = summary[g].after_before_additions ? nlohmann::json(*summary[g].after_before_additions)
                                                                          : nlohmann::json(nullptr);
      }
    }
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("teaching with the %s teacher on %s: %d sessions, people %s, order %s, rule %s, preset %s, done within %.2f units\n",
              host::TeacherName(config.teacher.kind), data_name.c_str(), sim.runs, host::PeopleName(config.people),
              host::OrderName(config.order), RuleName(l.rule), preset.c_str(), config.teacher.Tolerance());
  const bool growing = config.add_after > 0;
  std::printf("  %-12s %8s %8s %8s %8s%s\n", "gesture", "median", "p90", "taught", "after", growing ? "   before" : "");
  for (std::size_t g = 0; g < summary.size(); ++g) {
    char after[16] = "       -";
    if (summary[g].after) std::snprintf(after, sizeof after, "%8.2f", *summary[g].after);
    char before[24] = "";
    if (growing) {
      if (g >= static_cast<std::size_t>(config.add_after)) std::snprintf(before, sizeof before, "   added");
      else if (summary[g].after_before_additions) std::snprintf(before, sizeof before, " %8.2f", *summary[g].after_before_additions);
      else std::snprintf(before, sizeof before, "        -");
    }
    std::printf("  %-12s %8.1f %8.1f %8.2f %s%s\n", vocabulary.Key(static_cast<Gesture>(g)), summary[g].median,
                summary[g].p90, summary[g].taught, after, before);
  }
  if (growing) {
    std::printf("sessions start with the first %d gesture(s), the GNG pretrained on their recordings only; the others are\n"
                "added one at a time once those are done (before: 'after' of the first ones just before the first addition)\n",
                config.add_after);
  }
  std::printf("presses until taught (good + bad + done; a gesture not taught within %d presses counts as %d); after: the\n"
              "share of performances held back from the session (%s) that end within the tolerance once it ends\n"
              "('-': none was held back)\n",
              config.max_presses, config.max_presses,
              config.people == host::People::kOne ? "a third of the person's repetitions" : "the windows it did not perform");
  for (const std::string& f : written) std::printf("wrote %s\n", f.c_str());
  if (!trace.empty()) std::printf("wrote %s (every performance)\n", trace.c_str());
}

}  // namespace

void AddTeach(CLI::App& app) {
  struct Args {
    std::string data = "ideal";
    std::string model;
    int port = 8765;
    std::string host = "127.0.0.1";
    std::vector<std::string> allow_hosts;
    std::uint64_t seed = 1;
    std::string radius = options::Spell(options::kRadius, LearnerConfig{}.radius);
    bool tty = false;
    int pretrain_epochs = 50;
    double rate = 4.0;
    bool verbose = false;
    std::string stream;
    std::string person;  // --person: the page as this one person of the data
    LiveOptions live;
    EngineOptions engine;
    DataOptions data_options;
    SimulateArgs sim;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "teach",
      "The human teacher: a local web page with the turtle, one button per gesture (come closer, go\n"
      "away, stop), good / bad / done, the GNG and an automatic teacher to watch. Each button performs a\n"
      "recorded window of that gesture from the dataset, where a live sensor would deliver one. The GNG\n"
      "is pretrained on the dataset first (as in the paper's protocol, docs/algorithm.md §6:\n"
      "--pretrain-epochs over 40 % of the samples, no actions), so gestures land on distinct nodes from\n"
      "the first performance. Everything is served by beckon itself (no network); the JSON API is in\n"
      "docs/teach.md. --tty runs the same loop in the terminal instead.\n\n"
      "Examples:\n"
      "  beckon teach                            # then open http://127.0.0.1:8765/\n"
      "  beckon teach --model robot.bkmi         # keeps what it learned in robot.bkmi\n"
      "  beckon teach --tty                      # keys 1 2 3, g b d, a, s, q\n"
      "  beckon teach --simulate noisy --data ../shared/data/msrc12   # 100 sessions with a simulated person\n\n"
      "The learner defaults to the few-rewards preset (--preset paper: the paper's learner).");
  cmd->add_option("--data", args->data, "ideal | ideal:DIR | DIR (a folder of recordings) | FILE | DIR,DIR,... (one dataset from several folders)")->capture_default_str();
  cmd->add_option("--model", args->model,
                  "model image file: loaded at start if it exists (the model's own settings are used), saved on "
                  "Save and at exit");
  cmd->add_option("--port", args->port, "port to listen on (0: any free port)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--host", args->host, "address to listen on; anything but a loopback address lets other machines in")
      ->capture_default_str();
  cmd->add_option("--allow-host", args->allow_hosts,
                  "another name the page may be opened under (a name of this machine in /etc/hosts); by default "
                  "only 127.0.0.1, localhost and [::1] with the port are answered, against DNS rebinding");
  cmd->add_option("--seed", args->seed, "seed of the dataset, pretraining and engine")->capture_default_str();
  AddChoice(*cmd, options::kRadiusOption, args->radius)->capture_default_str();
  cmd->add_flag("--tty", args->tty, "teach in the terminal instead of a web page");
  cmd->add_option("--pretrain-epochs", args->pretrain_epochs, "GNG pretraining epochs (0: start with an empty GNG)")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  cmd->add_option("--rate", args->rate, "automatic teacher: episodes per second")->check(CLI::Range(0.2, 20.0))->capture_default_str();
  cmd->add_flag("--verbose", args->verbose, "list every skipped window");
  const char* sg = "Simulated teaching (--simulate)";
  cmd->add_option("--simulate", args->sim.teacher,
                  "no page: teaching sessions with a simulated person, perfect (the goal teacher), visible (judges "
                  "where the turtle visibly ends, done within 0.5) or noisy (visible, silent 30 %, 10 % flipped, "
                  "leaning positive); prints presses until each gesture is taught")
      ->check(CLI::IsMember({"perfect", "visible", "noisy"}))->group(sg);
  cmd->add_option("--runs", args->sim.runs, "sessions, seeds --seed, --seed + 1, ...")->check(CLI::Range(1, 100000))->capture_default_str()->group(sg);
  cmd->add_option("--threads", args->sim.threads, "sessions in parallel (0: one per core)")->check(CLI::Range(0, 256))->capture_default_str()->group(sg);
  cmd->add_option("--out", args->sim.out, "folder for the plot and the --trace CSV")->capture_default_str()->group(sg);
  cmd->add_flag("--json", args->sim.json, "print one JSON object instead of the table")->group(sg);
  cmd->add_flag("--trace", args->sim.trace,
                "also write every performance (gesture, node, branch, action, reward, where the turtle ended) to "
                "teaching_<teacher>.csv in --out")->group(sg);
  cmd->add_option("--max-presses", args->sim.max_presses, "per gesture: not taught after this many presses")
      ->check(CLI::Range(1, 1000000))->capture_default_str()->group(sg);
  cmd->add_option("--tolerance", args->sim.tolerance, "done within this distance (default: the learner's done tolerance, its step length: few-rewards 1, paper 0.1; the page's too)")
      ->check(CLI::Range(0.001, 5.0))->group(sg);
  cmd->add_option("--silence", args->sim.silence, "noisy: share of performances without a reward")->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(sg);
  cmd->add_option("--flip", args->sim.flip, "noisy: share of rewards given the wrong way round")->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(sg);
  cmd->add_option("--lean", args->sim.lean, "noisy: extra share of bad outcomes called good")->check(CLI::Range(0.0, 1.0))->capture_default_str()->group(sg);
  cmd->add_option("--people", args->sim.people,
                  "one: each session is one person of --data (MSRC-12's subjects), the GNG pretrained on the other "
                  "people, a third of the person's repetitions held back to measure 'after'; all: everyone's windows pooled "
                  "(default: one where --data holds two people or more who each perform every gesture, as MSRC-12 does; else all)")
      ->check(CLI::IsMember({"all", "one"}))->group(sg);
  cmd->add_option("--person", args->person,
                  "the page (and --tty) as one person of --data (an MSRC-12 subject, e.g. p06): the buttons perform "
                  "only that person's windows, and the GNG is pretrained on everyone else's; with --simulate (--people one) "
                  "every session is that person");
  cmd->add_option("--order", args->sim.order,
                  "interleaved: a random gesture not yet taught each time; blocked: one gesture until it is taught, then the next")
      ->check(CLI::IsMember({"interleaved", "blocked"}))->capture_default_str()->group(sg);
  cmd->add_option("--add-after", args->sim.add_after,
                  "a vocabulary that grows: each session starts with the first N gestures, the GNG pretrained on their "
                  "recordings only (the others were never seen); once those are taught the others are added one at a time "
                  "(see --growth)")
      ->check(CLI::Range(1, static_cast<int>(kMaxGestures) - 1))->group(sg);  // and below the vocabulary's size
  cmd->add_option("--margin", args->sim.margin,
                  "visible, noisy: an end counts as closer only when closer by more than this (units; a person "
                  "does not see less)")->check(CLI::Range(0.0, 5.0))->capture_default_str()->group(sg);
  cmd->add_option("--stream", args->stream,
                  "spot gestures in a live stream of beckon-CSV lines, '-' (stdin) or tcp://127.0.0.1:PORT (listens; "
                  "reconnects): accepted ones are performed and wait for a reward, unknown ones are only shown")
      ->group("Live stream");
  // teach --stream pretrains on tag-centred windows (the page's), so it keeps issue 10's spotter
  // and threshold, whose windows are aligned alike; spot's defaults are the person spotter's.
  args->live.spotter = options::Spell(options::kSpotter, SpotMode::kExtension);
  args->live.reject_quantile = 1.0;
  args->live.reject_from = "training";
  AddLiveOptions(*cmd, args->live);
  AddEngineOptions(*cmd, args->engine, kPresetFewRewards);
  AddDataOptions(*cmd, args->data_options, options::Spell(options::kDescriptor, DescriptorKind::kStatistics));
  cmd->callback([args, cmd] {
    if (!args->model.empty()) {
      const std::filesystem::path parent = std::filesystem::absolute(args->model).parent_path();
      if (!std::filesystem::is_directory(parent)) {
        throw std::runtime_error("--model " + args->model + ": the folder " + parent.string() + " does not exist");
      }
      host::CheckWritable(args->model);  // a FIFO, a device, a write-protected file: now, not at exit
    }
    // A model keeps its own settings: left out, --descriptor is the model's.
    if (!args->model.empty() && cmd->count("--descriptor") == 0) {
      EngineConfig stored;
      const auto image = host::ReadFileBytes(args->model);
      if (image && ReadModelImageConfig(image->data(), image->size(), &stored) == Status::kOk) {
        args->data_options.descriptor = options::Spell(options::kDescriptor, stored.descriptor.kind);
      }
    }
    if (!args->stream.empty() && ParseChoice(options::kDescriptor, args->data_options.descriptor) == DescriptorKind::kStatistics) {
      // A live frame carries the followed hand, the hip and the shoulder centre only.
      if (cmd->count("--descriptor") > 0) {
        throw std::invalid_argument("--stream spots with the paper's descriptor: leave out --descriptor statistics");
      }
      args->data_options.descriptor = options::Spell(options::kDescriptor, DescriptorKind::kDynamicInstants);
    }
    const host::DatasetOptions dopt = MakeDatasetOptions(args->data_options);
    host::TeachData data = host::LoadTeachData(args->data, dopt, args->seed);
    ReportSkipped(data.dataset, args->verbose);
    // The page and the simulated stranger (--people one) pretrain on the data; the ideal
    // dataset's copies are plenty.
    if (const std::string warning = host::PretrainingWarning(data.dataset, host::SessionConfig{}.pretrain_fraction);
        !warning.empty() && args->pretrain_epochs > 0) {
      std::fprintf(stderr, "beckon teach: warning: %s\n", warning.c_str());
    }
    host::TeachConfig config;
    config.engine = MakeEngineConfig(args->engine);
    config.engine.learner.radius = ParseChoice(options::kRadius, args->radius);
    // A model keeps its own settings (as in replay); an option given that contradicts it is an error.
    if (!args->model.empty()) {
      if (const auto image = host::ReadFileBytes(args->model)) {
        EngineConfig stored;
        if (ReadModelImageConfig(image->data(), image->size(), &stored) == Status::kOk) {
          if (stored.descriptor.frame != dopt.descriptor.frame) {  // the buttons perform windows cut in dopt's frame
            const bool body = stored.descriptor.frame == DescriptorFrame::kBody;
            throw std::runtime_error(args->model + ": describes " + (body ? "body-relative" : "sensor-space") +
                                     " windows: add --descriptor-frame " + (body ? "body" : "sensor"));
          }
          if (stored.descriptor.kind != dopt.descriptor.kind) {  // the buttons perform windows described by dopt
            const char* kind = options::Spell(options::kDescriptor, stored.descriptor.kind);
            throw std::runtime_error(args->model + ": describes windows by " + kind + ": add --descriptor " + kind);
          }
          EngineConfig asked = config.engine;
          asked.descriptor = dopt.descriptor;  // --evolution and --evolution-steps
          (void)RequireExplicitOptionsMatch(*cmd, stored, asked, args->model);
        }
      }
    }
    config.seed = args->seed;
    config.pretrain_epochs = args->pretrain_epochs;
    if (!args->sim.teacher.empty()) {
      host::SessionConfig sc;
      sc.engine = config.engine;
      sc.teacher.kind = *host::ParseTeacherKind(args->sim.teacher);
      if (args->sim.tolerance > 0.0) sc.teacher.tolerance = args->sim.tolerance;
      sc.teacher = sc.teacher.For(sc.engine.learner);  // unset: the learner's, as the page's
      sc.teacher.silence = args->sim.silence;
      sc.teacher.flip = args->sim.flip;
      sc.teacher.lean = args->sim.lean;
      sc.teacher.margin = args->sim.margin;
      sc.teacher.Validate();
      sc.pretrain_epochs = args->pretrain_epochs;
      // A person teaches their own robot: one person where the data has people, else all pooled.
      sc.people = !args->sim.people.empty()         ? *host::ParsePeople(args->sim.people)
                  : host::PeopleWhoPerformEverything(data) ? host::People::kOne
                                                           : host::People::kAll;
      sc.order = *host::ParseOrder(args->sim.order);
      sc.person = args->person;
      sc.max_presses = args->sim.max_presses;
      sc.trace = args->sim.trace;
      sc.add_after = args->sim.add_after;
      if (sc.add_after > 0) {  // a usage error: the vocabulary is known only now
        try {
          host::CheckAddAfter(sc.add_after, data.dataset.vocabulary.size());
        } catch (const std::invalid_argument& e) {
          throw CLI::ValidationError(e.what());
        }
      }
      RunSimulation(data, sc, args->sim, args->data, args->engine.preset, args->seed);
      return;
    }
    if (!args->person.empty()) {
      if (!args->stream.empty()) throw std::invalid_argument("--person picks recorded windows: leave it out with --stream");
      data = host::AsPerson(std::move(data), args->person);
      config.pretrain_fraction = 1.0;  // all of the others' samples, as --people one
    }
    const host::Joint hand = LiveHand(dopt);
    RobotOut robot(RobotOutEndpoint(args->live, "the session's own lines"));
    const auto started = std::chrono::steady_clock::now();
    config.on_perform = [&robot, started](const Decision& d) {
      try {
        robot.Perform(d, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "beckon teach: %s\n", e.what());
      }
    };
    config.model_path = args->model;
    config.auto_rate_hz = args->rate;
    config.preset = args->engine.preset;
    InstallStopHandlers();
    host::TeachSession session(std::move(data), config);
    if (args->tty && !args->stream.empty()) throw std::invalid_argument("--stream shows its spots on the page: leave out --tty");
    if (args->tty) {
      RunTty(session);
    } else {
      RunServer(session, args->host, args->port, args->allow_hosts, args->stream, args->live, hand);
    }
    const std::string saved = session.SaveOnExit();
    if (!saved.empty()) std::printf("beckon teach: %s\n", saved.c_str());
  });
}

}  // namespace beckon::cli
