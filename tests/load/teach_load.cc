// teach_load: the loopback load and slow-client figures of `beckon teach` (docs/results.md).
// Not a test (timings are measurements, not assertions); it checks the state's consistency and
// counts failures.
//
//   teach_load load PORT PID [CLIENTS=16] [SECONDS=10]
//     CLIENTS keep-alive clients; each loops: GET /api/state, or POST /api/gesture then
//     POST /api/reward (a 409 there means another client's gesture replaced ours: counted, not
//     a failure). Prints requests/s, p50 / p99 latency, failures, the server's RSS (before,
//     after, peak) and whether the final state's counts equal the successful requests.
//   teach_load slow PORT PID [SLOW=20] [SECONDS=20]
//     SLOW sockets send a request one byte every 2 s; a probe (a fresh connection, GET
//     /api/state, 5 s timeout) every 0.5 s. Prints probes answered, their latency, then sends
//     SIGTERM to PID and prints how long the process took to exit.
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "loopback.h"  // tests/host

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

long RssKb(int pid, const char* field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) return std::stol(line.substr(std::string(field).size()));
  }
  return -1;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

// The state's revision in an answer's text; nullopt unless "revision" occurs exactly once.
std::optional<std::uint64_t> RevisionOf(const std::string& body) {
  static const std::string kKey = "\"revision\":";
  const std::size_t at = body.find(kKey);
  if (at == std::string::npos || body.find(kKey, at + 1) != std::string::npos) return std::nullopt;
  std::uint64_t value = 0;
  const char* first = body.data() + at + kKey.size();
  const auto [end, error] = std::from_chars(first, body.data() + body.size(), value);
  if (error != std::errc() || end == first) return std::nullopt;
  return value;
}

json StateOf(int port) {
  httplib::Client cli("127.0.0.1", port);
  auto r = cli.Get("/api/state");
  return r ? json::parse(r->body, nullptr, false) : json();
}

int Load(int port, int pid, int clients, int seconds) {
  const long rss_before = RssKb(pid, "VmRSS:");
  const json start = StateOf(port);  // the counts below are compared as differences
  const long episodes0 = start.is_object() ? start["rewards"]["episodes"].get<long>() : 0;
  const long good0 = start.is_object() ? start["rewards"]["good"].get<long>() : 0;
  std::mutex m;
  std::vector<double> ms;
  std::atomic<long> failures{0}, conflicts{0}, gestures{0}, rewards{0}, backwards{0}, unreadable{0};
  const Clock::time_point end = Clock::now() + std::chrono::seconds(seconds);
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_keep_alive(true);
      cli.set_tcp_nodelay(true);
      cli.set_read_timeout(10, 0);
      std::vector<double> mine;
      std::uint64_t revision = 0;
      unsigned k = static_cast<unsigned>(c);
      auto timed = [&](auto&& call) {
        const Clock::time_point t0 = Clock::now();
        httplib::Result r = call();
        mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (r && r->status == 200) {
          // The revision by text, not by parsing ~25 KB per answer: a parse costs this
          // machine's 2 cores more than the server's answer does. The key occurs once (the
          // state's); anything else is counted as unreadable.
          const std::optional<std::uint64_t> rev = RevisionOf(r->body);
          if (!rev) {
            ++unreadable;
          } else {
            if (*rev < revision) ++backwards;
            revision = *rev;
          }
        }
        return r;
      };
      static const char* kGestures[] = {"come_closer", "go_away", "stop"};
      while (Clock::now() < end) {
        k = k * 1103515245U + 12345U;
        if ((k >> 16) % 2 == 0) {
          auto r = timed([&] { return cli.Get("/api/state"); });
          if (!r || r->status != 200) ++failures;
          continue;
        }
        const std::string g = std::string("{\"gesture\": \"") + kGestures[(k >> 20) % 3] + "\"}";
        auto r = timed([&] { return cli.Post("/api/gesture", g, "application/json"); });
        if (!r || r->status != 200) {
          ++failures;
          continue;
        }
        ++gestures;
        auto w = timed([&] { return cli.Post("/api/reward", "{\"reward\": \"good\"}", "application/json"); });
        if (w && w->status == 200) {
          ++rewards;
        } else if (w && w->status == 409) {
          ++conflicts;
        } else {
          ++failures;
        }
      }
      const std::lock_guard<std::mutex> lock(m);
      ms.insert(ms.end(), mine.begin(), mine.end());
    });
  }
  for (std::thread& t : threads) t.join();
  const json st = StateOf(port);
  const long episodes = st.is_object() ? st["rewards"]["episodes"].get<long>() - episodes0 : -1;
  const long good = st.is_object() ? st["rewards"]["good"].get<long>() - good0 : -1;
  std::printf("clients %d, %d s: %zu requests, %.0f requests/s, p50 %.2f ms, p99 %.2f ms, max %.2f ms\n", clients,
              seconds, ms.size(), static_cast<double>(ms.size()) / seconds, Percentile(ms, 0.5), Percentile(ms, 0.99),
              Percentile(ms, 1.0));
  std::printf("failures %ld, reward conflicts (409) %ld, revision went backwards %ld, answers without one revision %ld\n",
              failures.load(), conflicts.load(), backwards.load(), unreadable.load());
  std::printf("state: episodes %ld (gestures answered 200: %ld), good %ld (rewards answered 200: %ld): %s\n", episodes,
              gestures.load(), good, rewards.load(),
              episodes == gestures.load() && good == rewards.load() ? "consistent" : "INCONSISTENT");
  std::printf("server RSS: %ld kB before, %ld kB after, peak %ld kB\n", rss_before, RssKb(pid, "VmRSS:"),
              RssKb(pid, "VmHWM:"));
  return failures == 0 && backwards == 0 && unreadable == 0 && episodes == gestures.load() && good == rewards.load() ? 0 : 1;
}

int Slow(int port, int pid, int slow, int seconds) {
  const std::string req = "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
  std::atomic<bool> done{false};
  std::atomic<long> cut{0};
  std::thread trickle([&] {
    std::vector<int> fds;
    std::vector<std::size_t> at;
    for (int i = 0; i < slow; ++i) {
      fds.push_back(beckon::test::ConnectLoopback(port));
      at.push_back(0);
    }
    while (!done) {
      for (std::size_t i = 0; i < fds.size(); ++i) {
        if (fds[i] < 0) continue;
        if (::send(fds[i], &req[at[i] % (req.size() - 2)], 1, MSG_NOSIGNAL) != 1) {
          ++cut;  // the server closed it
          ::close(fds[i]);
          fds[i] = beckon::test::ConnectLoopback(port);  // and the attacker comes back
        }
        ++at[i];
      }
      for (int t = 0; t < 20 && !done; ++t) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (int fd : fds) {
      if (fd >= 0) ::close(fd);
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  int asked = 0, answered = 0;
  std::vector<double> ms;
  const Clock::time_point end = Clock::now() + std::chrono::seconds(seconds);
  while (Clock::now() < end) {
    httplib::Client cli("127.0.0.1", port);
    cli.set_read_timeout(5, 0);
    cli.set_connection_timeout(5, 0);
    const Clock::time_point t0 = Clock::now();
    auto r = cli.Get("/api/state");
    ++asked;
    if (r && r->status == 200) {
      ++answered;
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::printf("%d slow sockets (one byte every 2 s), %d s: %d of %d probes answered, p50 %.2f ms, max %.2f ms; "
              "slow sockets cut by the server %ld times\n",
              slow, seconds, answered, asked, Percentile(ms, 0.5), Percentile(ms, 1.0), cut.load());
  const Clock::time_point t0 = Clock::now();
  ::kill(pid, SIGTERM);
  while (::kill(pid, 0) == 0 && Clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::printf("SIGTERM with %d slow sockets open: the process ended after %.2f s\n", slow,
              std::chrono::duration<double>(Clock::now() - t0).count());
  done = true;
  trickle.join();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: teach_load load PORT PID [CLIENTS] [SECONDS] | slow PORT PID [SLOW] [SECONDS]\n");
    return 2;
  }
  const std::string mode = argv[1];
  const int port = std::stoi(argv[2]);
  const int pid = std::stoi(argv[3]);
  if (mode == "load") return Load(port, pid, argc > 4 ? std::stoi(argv[4]) : 16, argc > 5 ? std::stoi(argv[5]) : 10);
  if (mode == "slow") return Slow(port, pid, argc > 4 ? std::stoi(argv[4]) : 20, argc > 5 ? std::stoi(argv[5]) : 20);
  std::fprintf(stderr, "teach_load: unknown mode %s\n", mode.c_str());
  return 2;
}
