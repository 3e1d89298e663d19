// beckon teach's server as an attacker and a careless client try it (issue 12): the Host
// guard, a port in use, slow clients, oversized heads and bodies, keep-alive, shutdown, and the
// headers of every answer. Raw sockets, so the requests are exactly the ones sent.
#include "teach/teach.h"

#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "beckon/teacher.h"
#include "datasets/dataset.h"
#include "people/simulated_teacher.h"
#include "robot/turtlesim.h"
#include "ideal_teach_data.h"
#include "loopback.h"
#include "temp_dir.h"

namespace bh = beckon::host;

namespace {

using beckon::test::IdealTeachData;

bh::TeachConfig Config(const std::string& model_path = "") {
  bh::TeachConfig c;
  c.seed = 1;
  c.pretrain_epochs = 1;
  c.model_path = model_path;
  return c;
}

struct Server {
  explicit Server(const bh::TeachServer::Limits& limits = bh::TeachServer::Limits(), const std::string& model = "")
      : session(std::make_unique<bh::TeachSession>(IdealTeachData(), Config(model))), server(*session, limits) {
    port = server.Bind("127.0.0.1", 0);
    server.Start();
  }
  ~Server() { server.Stop(); }
  std::unique_ptr<bh::TeachSession> session;
  bh::TeachServer server;
  int port = 0;
};

/// A client socket to 127.0.0.1:port; reads give up after 30 s so a stalled server fails the
/// test instead of hanging it.
class Socket {
 public:
  explicit Socket(int port, const std::string& address = "127.0.0.1") {
    const bool v6 = address.find(':') != std::string::npos;
    fd_ = ::socket(v6 ? AF_INET6 : AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd_ >= 0);
    timeval tv{30, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
    if (v6) {
      sockaddr_in6 a{};
      a.sin6_family = AF_INET6;
      a.sin6_port = htons(static_cast<std::uint16_t>(port));
      REQUIRE(::inet_pton(AF_INET6, address.c_str(), &a.sin6_addr) == 1);
      REQUIRE(::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0);
    } else {
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(port));
      REQUIRE(::inet_pton(AF_INET, address.c_str(), &a.sin_addr) == 1);
      REQUIRE(::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0);
    }
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  /// False once the server closed the connection (or refused more bytes).
  bool Send(const std::string& bytes) { return beckon::test::SendAllBytes(fd_, bytes); }

  /// One response: status line, headers and a Content-Length body ("" if the connection
  /// ended first).
  std::string Response() {
    for (;;) {
      const std::size_t end = buf_.find("\r\n\r\n");
      if (end != std::string::npos) {
        std::size_t length = 0;
        const std::size_t cl = Lower(buf_.substr(0, end)).find("content-length:");
        if (cl != std::string::npos) length = std::stoul(buf_.substr(cl + 15));
        if (buf_.size() >= end + 4 + length) {
          std::string r = buf_.substr(0, end + 4 + length);
          buf_.erase(0, end + 4 + length);
          return r;
        }
      }
      if (!Fill()) return "";
    }
  }

  /// Takes what has arrived so far, without waiting (an answer sent while we still send must be
  /// read before the server's close can reset the connection).
  void Collect() {
    char chunk[65536];
    ssize_t n = 0;
    while ((n = ::recv(fd_, chunk, sizeof(chunk), MSG_DONTWAIT)) > 0) buf_.append(chunk, static_cast<std::size_t>(n));
  }
  /// No more bytes from us.
  void Shut() { ::shutdown(fd_, SHUT_WR); }

  /// Everything until the server closes the connection.
  std::string Rest() {
    while (Fill()) {
    }
    std::string r;
    r.swap(buf_);
    return r;
  }

  int fd() const { return fd_; }

 private:
  static std::string Lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }
  bool Fill() {
    char chunk[65536];
    const ssize_t n = ::recv(fd_, chunk, sizeof(chunk), 0);
    if (n <= 0) return false;
    buf_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }
  int fd_ = -1;
  std::string buf_;
};

int StatusOf(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return 0;
  return std::stoi(response.substr(9, 3));
}

std::string Request(const std::string& method, const std::string& path, const std::string& host,
                    const std::string& body = "", const std::string& type = "application/json") {
  std::string r = method + " " + path + " HTTP/1.1\r\n";
  if (!host.empty()) r += "Host: " + host + "\r\n";
  if (method == "POST") r += "Content-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "\r\n" + body;
}

/// One request on a fresh connection; its status.
int Ask(int port, const std::string& request, const std::string& address = "127.0.0.1") {
  Socket s(port, address);
  REQUIRE(s.Send(request));
  return StatusOf(s.Response());
}

/// The body of a response.
std::string BodyOf(const std::string& response) {
  const std::size_t end = response.find("\r\n\r\n");
  return end == std::string::npos ? "" : response.substr(end + 4);
}

}  // namespace

TEST_CASE("teach server: the DNS-rebinding guard answers only the exact loopback names with the port") {
  Server s;
  const std::string p = ":" + std::to_string(s.port);
  for (const std::string& host : std::vector<std::string>{"127.attacker.example" + p, "127.0.0.1.nip.io" + p,
                                                          "localhost.attacker.example" + p, "attacker.example" + p,
                                                          "127.0.0.1:1", "localhost", "127.0.0.1"}) {
    CAPTURE(host);
    CHECK(Ask(s.port, Request("POST", "/api/reset", host, "{}")) == 403);
    CHECK(Ask(s.port, Request("GET", "/api/model", host)) == 403);
    CHECK(Ask(s.port, Request("POST", "/api/save", host, "{}")) == 403);
    CHECK(Ask(s.port, Request("POST", "/api/load", host, "{}")) == 403);
    CHECK(Ask(s.port, Request("GET", "/", host)) == 403);
  }
  for (const std::string& host : std::vector<std::string>{"127.0.0.1" + p, "localhost" + p, "LocalHost" + p, "[::1]" + p}) {
    CAPTURE(host);
    CHECK(Ask(s.port, Request("GET", "/api/state", host)) == 200);
  }
  // HTTP/1.1 without Host is malformed (RFC 9112 §3.2); HTTP/1.0 has no Host.
  CHECK(Ask(s.port, Request("GET", "/api/state", "")) == 400);
  CHECK(Ask(s.port, "GET /api/state HTTP/1.0\r\n\r\n") == 200);
  // A name given explicitly (--allow-host) is answered with the port, nothing more.
  s.server.AllowHost("Robot.Local");
  CHECK(Ask(s.port, Request("GET", "/api/state", "robot.local" + p)) == 200);
  CHECK(Ask(s.port, Request("GET", "/api/state", "robot.local.attacker.example" + p)) == 403);
  CHECK(s.server.ExposureWarning().empty());
}

TEST_CASE("teach server: bound to a non-loopback address it says what it exposes") {
  bh::TeachSession session(IdealTeachData(), Config());
  bh::TeachServer server(session);
  (void)server.Bind("0.0.0.0", 0);
  const std::string warning = server.ExposureWarning();
  CHECK(warning.find("not a loopback address") != std::string::npos);
  CHECK(warning.find("download the model") != std::string::npos);
}

TEST_CASE("teach server: a second server on a port in use does not start") {
  Server first;
  bh::TeachSession session(IdealTeachData(), Config());
  bh::TeachServer second(session);
  CHECK_THROWS_WITH_AS((void)second.Bind("127.0.0.1", first.port), doctest::Contains("in use"), std::runtime_error);
  CHECK(Ask(first.port, Request("GET", "/api/state", "127.0.0.1:" + std::to_string(first.port))) == 200);
}

TEST_CASE("teach server: slow clients are answered 408 and closed, and do not stall the others") {
  bh::TeachServer::Limits limits;
  limits.head = std::chrono::milliseconds(400);
  limits.workers = 8;
  Server s(limits);
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  // Six clients trickle a request, one byte every 50 ms (each byte well within any per-read
  // timeout); the head deadline ends them however steadily they trickle.
  const std::string slow_request = Request("GET", "/api/state", host);
  std::vector<std::unique_ptr<Socket>> slow;
  for (int i = 0; i < 6; ++i) slow.push_back(std::make_unique<Socket>(s.port));
  std::thread trickle([&] {
    for (std::size_t k = 0; k + 1 < slow_request.size() && k < 100; ++k) {
      for (auto& c : slow) (void)::send(c->fd(), &slow_request[k], 1, MSG_NOSIGNAL);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  // Meanwhile every probe is answered.
  for (int i = 0; i < 8; ++i) CHECK(Ask(s.port, Request("GET", "/api/state", host)) == 200);
  for (auto& c : slow) {
    const std::string answer = c->Rest();
    CHECK(StatusOf(answer) == 408);
    CHECK(answer.find("\"request-timeout\"") != std::string::npos);
  }
  trickle.join();
}

TEST_CASE("teach server: stopping closes idle and half-sent connections at once") {
  bh::TeachServer::Limits limits;
  limits.head = std::chrono::minutes(10);  // the deadline cannot be what ends them
  limits.idle = std::chrono::minutes(10);
  auto s = std::make_unique<Server>(limits);
  const std::string host = "127.0.0.1:" + std::to_string(s->port);
  std::vector<std::unique_ptr<Socket>> clients;
  for (int i = 0; i < 6; ++i) {
    clients.push_back(std::make_unique<Socket>(s->port));
    REQUIRE(clients.back()->Send("GET /api/state HTTP/1.1\r\nHo"));  // half a request
  }
  auto idle = std::make_unique<Socket>(s->port);  // a keep-alive connection between requests
  REQUIRE(idle->Send(Request("GET", "/api/state", host)));
  REQUIRE(StatusOf(idle->Response()) == 200);
  s->server.Stop();
  for (auto& c : clients) CHECK(c->Rest().empty());  // closed without an answer, not a 408
  CHECK(idle->Rest().empty());
}

TEST_CASE("teach server: heads and bodies are bounded (431, 413), chunked included") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  SUBCASE("too many header lines") {
    std::string r = "GET /api/state HTTP/1.1\r\nHost: " + host + "\r\n";
    for (int i = 0; i < 200; ++i) r += "X-Pad-" + std::to_string(i) + ": 1\r\n";
    Socket c(s.port);
    (void)c.Send(r + "\r\n");
    c.Shut();
    const std::string answer = c.Rest();
    CHECK(StatusOf(answer) == 431);
    CHECK(answer.find("\"headers-too-large\"") != std::string::npos);
  }
  SUBCASE("a huge head without an end") {
    Socket c(s.port);
    std::string r = "GET /api/state HTTP/1.1\r\nHost: " + host + "\r\n";
    bool sent = c.Send(r);
    for (int i = 0; i < 1024 && sent; ++i) {
      sent = c.Send("X-Pad: " + std::string(1000, 'a') + "\r\n");  // 1 MiB in all
      c.Collect();
    }
    c.Shut();
    CHECK(StatusOf(c.Rest()) == 431);
  }
  SUBCASE("a declared body over 8 MiB is refused before it is sent") {
    Socket c(s.port);
    REQUIRE(c.Send("POST /api/upload HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/octet-stream\r\nContent-Length: 268435456\r\n\r\n"));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 413);
    CHECK(answer.find("Connection: close") != std::string::npos);
  }
  SUBCASE("a chunked body over 8 MiB") {
    Socket c(s.port);
    REQUIRE(c.Send("POST /api/upload HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/octet-stream\r\nTransfer-Encoding: chunked\r\n\r\n"));
    const std::string chunk = "10000\r\n" + std::string(0x10000, 'x') + "\r\n";
    std::size_t sent = 0;
    while (sent < (std::size_t{32} << 20) && c.Send(chunk)) {
      sent += 0x10000;
      c.Collect();
    }
    CHECK(sent < (std::size_t{32} << 20));  // the server stopped reading: 256 MiB would never be read
    c.Shut();
    CHECK(StatusOf(c.Rest()) == 413);
  }
  SUBCASE("a chunked body within the limit is read") {
    Socket c(s.port);
    REQUIRE(c.Send("POST /api/load HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/octet-stream\r\nTransfer-Encoding: chunked\r\n\r\n"
                   "5\r\nhello\r\n0\r\n\r\n"));
    CHECK(StatusOf(c.Response()) == 422);  // read, and refused as an image
  }
  CHECK(Ask(s.port, Request("GET", "/api/state", host)) == 200);
}

TEST_CASE("teach server: one keep-alive connection serves many requests") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  Socket c(s.port);
  for (int i = 0; i < 50; ++i) {
    CAPTURE(i);
    REQUIRE(c.Send(i % 2 == 0 ? Request("GET", "/api/state", host)
                              : Request("POST", "/api/gesture", host, R"({"gesture": "stop"})")));
    const std::string answer = c.Response();
    REQUIRE(StatusOf(answer) == 200);
    CHECK(answer.find("Connection: close") == std::string::npos);
  }
}

TEST_CASE("teach server: every answer says nosniff, and a 404 does not echo the path") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  for (const std::string& request : std::vector<std::string>{Request("GET", "/api/state", host), Request("GET", "/api/model", host), Request("GET", "/", host),
        Request("GET", "/<script>alert(1)</script>", host), Request("POST", "/api/reward", host, "{}"),
        Request("GET", "/api/state", "evil.example")}) {
    Socket c(s.port);
    REQUIRE(c.Send(request));
    const std::string answer = c.Response();
    CAPTURE(answer.substr(0, 200));
    CHECK(answer.find("X-Content-Type-Options: nosniff") != std::string::npos);
    CHECK(answer.find("<script>") == std::string::npos);
  }
}

TEST_CASE("teach: a save that fails says so (500 write-failed), and --model must be a regular file") {
  beckon::test::TempDir dir;
  const std::string path = dir.Path("robot.bkmi");
  Server s(bh::TeachServer::Limits(), path);
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  CHECK(Ask(s.port, Request("POST", "/api/save", host, "{}")) == 200);
  std::filesystem::permissions(path, std::filesystem::perms::owner_read);
  Socket c(s.port);
  REQUIRE(c.Send(Request("POST", "/api/save", host, "{}")));
  const std::string answer = c.Response();
  CHECK(StatusOf(answer) == 500);
  CHECK(answer.find("\"write-failed\"") != std::string::npos);
  CHECK(answer.find("write-protected") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));

  CHECK_THROWS_WITH_AS(bh::TeachSession(IdealTeachData(), Config("/dev/zero")), doctest::Contains("is a device"),
                       std::runtime_error);
  const std::string fifo = dir.Path("fifo.bkmi");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  CHECK_THROWS_WITH_AS(bh::TeachSession(IdealTeachData(), Config(fifo)), doctest::Contains("is a FIFO"), std::runtime_error);
}

// --- issue 24 -------------------------------------------------------------------------------

namespace {

/// Names /etc/hosts maps to a loopback address, besides localhost (Debian: 127.0.1.1 HOSTNAME).
std::vector<std::string> LoopbackNamesFromHosts() {
  std::vector<std::string> names;
  std::ifstream in("/etc/hosts");
  std::string line;
  while (std::getline(in, line) && names.size() < 2) {
    std::istringstream fields(line.substr(0, line.find('#')));
    std::string address;
    std::string name;
    if (!(fields >> address) || (address.rfind("127.", 0) != 0 && address != "::1")) continue;
    while (fields >> name && names.size() < 2) {
      if (name.find("localhost") == std::string::npos) names.push_back(name);
    }
  }
  return names;
}

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("teach server: the rebinding guard is decided from the bound socket, for every loopback spelling (issue 24)") {
  std::vector<std::string> spellings = {"127.1", "2130706433", "0:0:0:0:0:0:0:1", ""};
  for (const std::string& name : LoopbackNamesFromHosts()) spellings.push_back(name);
  for (const std::string& spelling : spellings) {
    CAPTURE(spelling);
    bh::TeachSession session(IdealTeachData(), Config());
    bh::TeachServer server(session);
    const int port = server.Bind(spelling, 0);
    server.Start();
    // Where the spelling binds, as httplib resolves it (the first address; "" is no name).
    addrinfo hints{};
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* found = nullptr;
    REQUIRE(::getaddrinfo(spelling.empty() ? nullptr : spelling.c_str(), "80", &hints, &found) == 0);
    char text[INET6_ADDRSTRLEN] = {};
    if (found->ai_family == AF_INET6) {
      ::inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(found->ai_addr)->sin6_addr, text, sizeof text);
    } else {
      ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
    }
    ::freeaddrinfo(found);
    const std::string address = text;
    CAPTURE(address);
    REQUIRE((address.rfind("127.", 0) == 0 || address == "::1"));
    CHECK(server.address() == address);
    CHECK(server.ExposureWarning().empty());
    const std::string p = ":" + std::to_string(port);
    for (const std::string& host : {"rebind.attacker.example" + p, "attacker.example" + p}) {
      CHECK(Ask(port, Request("POST", "/api/reset", host, "{}"), address) == 403);
      CHECK(Ask(port, Request("POST", "/api/save", host, "{}"), address) == 403);
      CHECK(Ask(port, Request("POST", "/api/load", host, "{}"), address) == 403);
      CHECK(Ask(port, Request("POST", "/api/gesture", host, R"({"gesture": "stop"})"), address) == 403);
      CHECK(Ask(port, Request("GET", "/api/model", host), address) == 403);
      CHECK(Ask(port, Request("GET", "/api/state", host), address) == 403);
      CHECK(Ask(port, Request("GET", "/", host), address) == 403);
    }
    CHECK(Ask(port, Request("GET", "/api/state", "localhost" + p), address) == 200);
    server.Stop();
  }
}

TEST_CASE("teach: a model path that becomes a symbolic link is never written through (issue 24)") {
  beckon::test::TempDir dir;
  const std::string path = dir.Path("robot.bkmi");
  Server s(bh::TeachServer::Limits(), path);
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  REQUIRE(Ask(s.port, Request("POST", "/api/save", host, "{}")) == 200);
  // Another user replaces the model by a link to a file of ours.
  const std::string victim = dir.Path("notes.txt");
  std::ofstream(victim) << "my notes\n";
  std::filesystem::remove(path);
  std::filesystem::create_symlink(victim, path);
  Socket c(s.port);
  REQUIRE(c.Send(Request("POST", "/api/save", host, "{}")));
  const std::string answer = c.Response();
  CHECK(StatusOf(answer) == 500);
  CHECK(answer.find("\"write-failed\"") != std::string::npos);
  CHECK(answer.find("is a symbolic link") != std::string::npos);
  std::ifstream in(victim);
  CHECK(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()) == "my notes\n");
  CHECK(std::filesystem::is_symlink(path));
  // A model path that is a link from the start is refused before serving.
  CHECK_THROWS_WITH_AS(bh::TeachSession(IdealTeachData(), Config(path)), doctest::Contains("symbolic link"), std::runtime_error);
}

TEST_CASE("teach server: 400 idle and half-sent connections do not delay a normal request (issue 24)") {
  // The default 64 workers; the idle and head limits long enough that no connection times out
  // while the test runs, however loaded the machine: this test is about the workers not being
  // held (the limits themselves are the slow-clients test's).
  bh::TeachServer::Limits limits;
  limits.idle = std::chrono::minutes(10);
  limits.head = std::chrono::minutes(10);
  limits.request = std::chrono::minutes(10);
  Server s(limits);
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  std::vector<std::unique_ptr<Socket>> held;
  for (int i = 0; i < 100; ++i) {  // keep-alive connections between requests
    held.push_back(std::make_unique<Socket>(s.port));
    REQUIRE(held.back()->Send(Request("GET", "/api/state", host)));
    REQUIRE(StatusOf(held.back()->Response()) == 200);
  }
  for (int i = 0; i < 150; ++i) held.push_back(std::make_unique<Socket>(s.port));  // connected, silent
  for (int i = 0; i < 150; ++i) {                                                   // half a head
    held.push_back(std::make_unique<Socket>(s.port));
    REQUIRE(held.back()->Send("POST /api/reset HTTP/1.1\r\nHost: " + host + "\r\nContent-Ty"));
  }
  double worst = 0.0;
  for (int i = 0; i < 10; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(Ask(s.port, Request(i % 2 == 0 ? "GET" : "POST", i % 2 == 0 ? "/api/state" : "/api/gesture", host,
                              R"({"gesture": "stop"})")) == 200);
    worst = std::max(worst, SecondsSince(t0));
  }
  MESSAGE("slowest of 10 requests beside 400 idle and half-sent connections: " << worst * 1000.0 << " ms");
  CHECK(worst < 1.0);
  // The held ones are still served as before: a half-sent head, completed, is answered.
  REQUIRE(held.back()->Send("pe: application/json\r\nContent-Length: 2\r\n\r\n{}"));
  CHECK(StatusOf(held.back()->Response()) == 200);
  REQUIRE(held.front()->Send(Request("GET", "/api/state", host)));  // keep-alive, within its idle limit
  CHECK(StatusOf(held.front()->Response()) == 200);
}

TEST_CASE("teach server: an empty POST is answered at once, /api/undo checks its body, an error does not echo 64 KiB (issue 24)") {
  beckon::test::TempDir dir;
  Server s(bh::TeachServer::Limits(), dir.Path("robot.bkmi"));
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  {
    // No Content-Length, no Transfer-Encoding: the body has length 0 (RFC 9112 §6.3).
    Socket c(s.port);
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE(c.Send("POST /api/save HTTP/1.1\r\nHost: " + host + "\r\nContent-Type: application/json\r\n\r\n"));
    CHECK(StatusOf(c.Response()) == 200);
    CHECK(SecondsSince(t0) < 1.0);
    // The connection stays framed: the next request on it is answered too.
    REQUIRE(c.Send("POST /api/reset HTTP/1.1\r\nHost: " + host + "\r\nContent-Type: application/json\r\n\r\n" +
                   Request("GET", "/api/state", host)));
    CHECK(StatusOf(c.Response()) == 200);
    CHECK(StatusOf(c.Response()) == 200);
  }
  REQUIRE(Ask(s.port, Request("POST", "/api/gesture", host, R"({"gesture": "stop"})")) == 200);
  REQUIRE(Ask(s.port, Request("POST", "/api/reward", host, R"({"reward": 1})")) == 200);
  {
    Socket c(s.port);
    REQUIRE(c.Send(Request("POST", "/api/undo", host, "{")));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 400);
    CHECK(answer.find("\"bad-json\"") != std::string::npos);
  }
  CHECK(Ask(s.port, Request("POST", "/api/undo", host, R"({"x": [1)")) == 400);
  CHECK(Ask(s.port, Request("POST", "/api/undo", host, "{}")) == 200);  // the reward was still there to undo
  CHECK(Ask(s.port, Request("POST", "/api/undo", host, "{}")) == 409);
  CHECK(Ask(s.port, Request("POST", "/api/undo", host)) == 409);  // an empty body is allowed (and nothing is left)
  {
    Socket c(s.port);
    REQUIRE(c.Send(Request("POST", "/api/gesture", host, R"({"gesture": ")" + std::string(60000, 'x') + "\"}")));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 400);
    CHECK(answer.find("\"unknown-gesture\"") != std::string::npos);
    CHECK(BodyOf(answer).size() < 300);
  }
}

TEST_CASE("teach server: two Host headers, Expect with a huge body, a long header line, a long URL, upload errors (issue 24)") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  SUBCASE("two Host headers are 400") {
    Socket c(s.port);
    REQUIRE(c.Send("GET /api/state HTTP/1.1\r\nHost: " + host + "\r\nHost: attacker.example\r\n\r\n"));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 400);
    CHECK(answer.find("more than one Host") != std::string::npos);
  }
  SUBCASE("Expect: 100-continue with a 1 GB body is 413 at once, no 100 Continue first") {
    Socket c(s.port);
    REQUIRE(c.Send("POST /api/upload HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/octet-stream\r\nContent-Length: 1073741824\r\nExpect: 100-continue\r\n\r\n"));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 413);
    CHECK(answer.find("\"payload-too-large\"") != std::string::npos);
    // A small body still gets its 100 Continue, and is then read.
    Socket d(s.port);
    REQUIRE(d.Send("POST /api/reset HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/json\r\nContent-Length: 2\r\nExpect: 100-continue\r\n\r\n"));
    CHECK(StatusOf(d.Response()) == 100);
    REQUIRE(d.Send("{}"));
    CHECK(StatusOf(d.Response()) == 200);
  }
  SUBCASE("a single 60 KiB header line is 431") {
    Socket c(s.port);
    (void)c.Send("GET /api/state HTTP/1.1\r\nHost: " + host + "\r\nX-Pad: " + std::string(60 << 10, 'a') + "\r\n\r\n");
    c.Shut();
    const std::string answer = c.Rest();
    CHECK(StatusOf(answer) == 431);
    CHECK(answer.find("\"headers-too-large\"") != std::string::npos);
  }
  SUBCASE("a 60 KB URL is 414 uri-too-long, as docs/teach.md lists it") {
    Socket c(s.port);
    (void)c.Send("GET /api/state?" + std::string(60000, 'q') + " HTTP/1.1\r\nHost: " + host + "\r\n\r\n");
    c.Shut();
    const std::string answer = c.Rest();
    CHECK(StatusOf(answer) == 414);
    CHECK(answer.find("\"uri-too-long\"") != std::string::npos);
    std::ifstream doc(std::string(BECKON_SOURCE_DIR) + "/docs/teach.md");
    const std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
    CHECK(text.find("| 414 | `uri-too-long` |") != std::string::npos);
  }
  SUBCASE("an upload error names the file") {
    Socket c(s.port);
    REQUIRE(c.Send(Request("POST", "/api/upload?name=walk.csv", host, "timestamp_us,HAND_RIGHT.x\n1,\x01\n",
                           "application/octet-stream")));
    const std::string answer = c.Response();
    CHECK(StatusOf(answer) == 422);
    CHECK(answer.find("walk.csv") != std::string::npos);
  }
  CHECK(Ask(s.port, Request("GET", "/api/state", host)) == 200);
}

TEST_CASE("teach server: two different Content-Lengths are 400, and a 400 closes the connection (issue 24)") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  {
    Socket c(s.port);
    REQUIRE(c.Send("POST /api/reset HTTP/1.1\r\nHost: " + host +
                   "\r\nContent-Type: application/json\r\nContent-Length: 2\r\nContent-Length: 40\r\n\r\n{}" +
                   Request("GET", "/api/state", host)));
    c.Shut();
    const std::string rest = c.Rest();
    CHECK(StatusOf(rest) == 400);
    CHECK(rest.find("two different Content-Length") != std::string::npos);
    CHECK(Count(rest, "HTTP/1.1 ") == 1);  // closed: the request behind it is not answered
  }
  {
    // One garbage request, with what look like requests behind it: one answer, then closed.
    Socket c(s.port);
    std::string garbage = "GARBAGE\r\n";
    for (int i = 0; i < 7; ++i) garbage += "GET /api/state HTTP/1.1\r\nHost: " + host + "\r\n\r\n";
    REQUIRE(c.Send(garbage));
    c.Shut();
    const std::string rest = c.Rest();
    CHECK(StatusOf(rest) == 400);
    CHECK(Count(rest, "HTTP/1.1 ") == 1);
  }
  // The same length twice is one length.
  Socket c(s.port);
  REQUIRE(c.Send("POST /api/reset HTTP/1.1\r\nHost: " + host +
                 "\r\nContent-Type: application/json\r\nContent-Length: 2\r\nContent-Length: 2\r\n\r\n{}"));
  CHECK(StatusOf(c.Response()) == 200);
}

TEST_CASE("teach server: GET /api/constants gives the page the world, the gestures and the person's eye") {
  Server s;
  const std::string host = "127.0.0.1:" + std::to_string(s.port);
  Socket c(s.port);
  REQUIRE(c.Send(Request("GET", "/api/constants", host)));
  const std::string answer = c.Response();
  REQUIRE(StatusOf(answer) == 200);
  const std::size_t body = answer.find("\r\n\r\n");
  REQUIRE(body != std::string::npos);
  const nlohmann::json constants = nlohmann::json::parse(answer.substr(body + 4));
  CHECK(constants == bh::TeachConstants());
  // The facts themselves, from their homes: turtlesim's world, the core's gestures, the
  // simulated person's margin and streak; the state's world is the same world.
  CHECK(constants["world"]["spawn"]["x"].get<double>() == bh::kSpawnX);
  CHECK(constants["world"]["size"].get<double>() == doctest::Approx(bh::kWorldSize).epsilon(1e-5));
  REQUIRE(constants["gestures"].size() == beckon::kPaperGestures);
  for (std::size_t g = 0; g < beckon::kPaperGestures; ++g) {
    CHECK(constants["gestures"][g]["key"] == beckon::GestureKey(static_cast<beckon::Gesture>(g)));
    CHECK(constants["gestures"][g]["title"] == beckon::GestureTitle(static_cast<beckon::Gesture>(g)));
  }
  CHECK(constants["person"]["margin"].get<double>() == bh::TeacherConfig{}.margin);
  CHECK(constants["person"]["streak"].get<int>() == bh::SessionConfig{}.taught_streak);
  nlohmann::json world = s.session->State()["world"];
  world.erase("tolerance");
  CHECK(world == constants["world"]);
}
