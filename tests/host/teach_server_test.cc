// beckon teach's server as an attacker and a careless client try it (issue 12): the Host
// guard, a port in use, slow clients, oversized heads and bodies, keep-alive, shutdown, and the
// headers of every answer. Raw sockets, so the requests are exactly the ones sent.
#include "beckon/host/teach.h"

#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "beckon/host/dataset.h"
#include "temp_dir.h"

namespace bh = beckon::host;

namespace {

const bh::TeachData& Data() {
  static const bh::TeachData data = bh::LoadTeachData("ideal", bh::DatasetOptions{}, 1);
  return data;
}

bh::TeachConfig Config(const std::string& model_path = "") {
  bh::TeachConfig c;
  c.seed = 1;
  c.pretrain_epochs = 1;
  c.model_path = model_path;
  return c;
}

struct Server {
  explicit Server(const bh::TeachServer::Limits& limits = bh::TeachServer::Limits(), const std::string& model = "")
      : session(std::make_unique<bh::TeachSession>(Data(), Config(model))), server(*session, limits) {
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
  explicit Socket(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd_ >= 0);
    timeval tv{30, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0);
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  /// False once the server closed the connection (or refused more bytes).
  bool Send(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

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
int Ask(int port, const std::string& request) {
  Socket s(port);
  REQUIRE(s.Send(request));
  return StatusOf(s.Response());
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
  bh::TeachSession session(Data(), Config());
  bh::TeachServer server(session);
  (void)server.Bind("0.0.0.0", 0);
  const std::string warning = server.ExposureWarning();
  CHECK(warning.find("not a loopback address") != std::string::npos);
  CHECK(warning.find("download the model") != std::string::npos);
}

TEST_CASE("teach server: a second server on a port in use does not start") {
  Server first;
  bh::TeachSession session(Data(), Config());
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

  CHECK_THROWS_WITH_AS(bh::TeachSession(Data(), Config("/dev/zero")), doctest::Contains("is a device"),
                       std::runtime_error);
  const std::string fifo = dir.Path("fifo.bkmi");
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  CHECK_THROWS_WITH_AS(bh::TeachSession(Data(), Config(fifo)), doctest::Contains("is a FIFO"), std::runtime_error);
}
