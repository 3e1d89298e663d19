#include "formats/live_io.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace beckon::host {

Endpoint ParseEndpoint(const std::string& text, bool allow_file, bool allow_remote) {
  Endpoint e;
  e.text = text;
  const std::string usage = allow_file ? "'-', a file or tcp://127.0.0.1:PORT" : "'-' or tcp://127.0.0.1:PORT";
  if (text == "-") return e;
  if (text.rfind("tcp://", 0) == 0) {
    const std::string rest = text.substr(6);
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) throw std::invalid_argument(text + ": expected " + usage);
    e.kind = Endpoint::Kind::kTcp;
    e.host = rest.substr(0, colon);
    if (e.host == "localhost") e.host = "127.0.0.1";
    try {
      std::size_t used = 0;
      e.port = std::stoi(rest.substr(colon + 1), &used);
      if (used != rest.size() - colon - 1) throw std::invalid_argument("port");
    } catch (const std::exception&) {
      throw std::invalid_argument(text + ": the port must be a number 0..65535");
    }
    if (e.port < 0 || e.port > 65535) throw std::invalid_argument(text + ": the port must be a number 0..65535");
    in_addr addr{};
    if (inet_pton(AF_INET, e.host.c_str(), &addr) != 1) throw std::invalid_argument(text + ": the host must be an IPv4 address");
    if (e.host != "127.0.0.1" && !allow_remote) {
      throw std::invalid_argument(text + ": only loopback (127.0.0.1) unless --allow-remote is given");
    }
    return e;
  }
  if (!allow_file) throw std::invalid_argument(text + ": expected " + usage);
  e.kind = Endpoint::Kind::kFile;
  e.path = text;
  return e;
}

namespace {
sockaddr_in Address(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  (void)inet_pton(AF_INET, e.host.c_str(), &a.sin_addr);
  return a;
}
}  // namespace

LineSource::LineSource(const Endpoint& endpoint, std::size_t max_line, std::chrono::milliseconds stall,
                       std::chrono::milliseconds idle)
    : max_line_(max_line), stall_(stall), idle_(idle) {
  if (endpoint.kind == Endpoint::Kind::kStdio) {
    fd_ = STDIN_FILENO;
    return;
  }
  if (endpoint.kind != Endpoint::Kind::kTcp) throw std::invalid_argument(endpoint.text + ": not a stream");
  tcp_ = true;
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  (void)::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a = Address(endpoint);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error(endpoint.text + ": cannot listen: " + why);
  }
  socklen_t len = sizeof a;
  (void)::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

LineSource::~LineSource() {
  if (tcp_ && fd_ >= 0) ::close(fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

bool LineSource::Fill() {
  char chunk[4096];
  const ssize_t n = ::read(fd_, chunk, sizeof chunk);
  if (n <= 0) return false;
  buf_.append(chunk, static_cast<std::size_t>(n));
  return true;
}

LineSource::Event LineSource::Drop(Event why, std::string* line) {
  // A partial line is not a frame, but it is counted (partial_bytes).
  *line = skipping_ ? std::string() : buf_;
  const bool partial = !buf_.empty() || skipping_;
  partial_bytes_ = skipped_bytes_ + buf_.size();
  partial_too_long_ = skipping_;
  buf_.clear();
  skipping_ = false;
  skipped_bytes_ = 0;
  if (!tcp_) {
    ended_ = true;
    return partial ? Event::kDisconnected : Event::kEnd;
  }
  ::close(fd_);
  fd_ = -1;
  return why;
}

LineSource::Event LineSource::Next(std::string* line) {
  using Clock = std::chrono::steady_clock;
  line->clear();
  for (;;) {
    if (ended_) return Event::kEnd;
    // A complete line in the buffer?
    const std::size_t nl = buf_.find('\n');
    if (nl != std::string::npos) {
      const bool skipped = skipping_;
      if (!skipping_) *line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      skipping_ = false;
      skipped_bytes_ = 0;
      active_at_ = Clock::now();
      if (skipped) return Event::kTooLong;
      if (!line->empty() && line->back() == '\r') line->pop_back();
      return Event::kLine;
    }
    if (buf_.size() > max_line_) {  // drop what we have and skip to the line's end
      skipped_bytes_ += buf_.size();
      buf_.clear();
      if (!skipping_) {
        skipping_ = true;
      }
    }
    if (fd_ < 0) {  // TCP: wait for a peer
      pollfd p{listen_fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, static_cast<int>(stall_.count()));
      if (r == 0) return Event::kStall;
      if (r < 0) {
        if (errno == EINTR) continue;
        ended_ = true;
        continue;
      }
      fd_ = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd_ < 0) continue;
      active_at_ = Clock::now();
      return Event::kConnected;
    }
    // A TCP peer's idle time runs from its connection or its last line; the stall report
    // comes every stall time meanwhile.
    auto wait = stall_;
    bool idle_first = false;
    if (tcp_ && idle_.count() > 0) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(active_at_ + idle_ - Clock::now());
      if (left.count() <= 0) return Drop(Event::kIdle, line);
      if (left < wait) {
        wait = left;
        idle_first = true;
      }
    }
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(wait.count()));
    if (r == 0) {
      if (idle_first) continue;  // the idle time is up: dropped above
      return Event::kStall;
    }
    if (r < 0 && errno == EINTR) continue;
    if (r > 0 && Fill()) continue;
    return Drop(Event::kDisconnected, line);
  }
}

LineSink::LineSink(const Endpoint& endpoint, std::chrono::milliseconds connect_wait) {
  switch (endpoint.kind) {
    case Endpoint::Kind::kStdio:
      fd_ = STDOUT_FILENO;
      return;
    case Endpoint::Kind::kFile:
      fd_ = ::open(endpoint.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd_ < 0) throw std::runtime_error(endpoint.path + ": cannot write: " + std::strerror(errno));
      owned_ = true;
      return;
    case Endpoint::Kind::kTcp:
      break;
  }
  const auto until = std::chrono::steady_clock::now() + connect_wait;
  for (;;) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    sockaddr_in a = Address(endpoint);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) break;
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    if (std::chrono::steady_clock::now() >= until) throw std::runtime_error(endpoint.text + ": cannot connect: " + why);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  owned_ = true;
}

LineSink::~LineSink() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

bool LineSink::Write(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::send(fd_, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) {  // stdout or a file
      const ssize_t w = ::write(fd_, text.data() + done, text.size() - done);
      if (w <= 0) return false;
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace beckon::host
