// See http_guard.h.
#include "http_guard.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include <nlohmann/json.hpp>

namespace beckon::host::http {

namespace {

using Clock = std::chrono::steady_clock;

thread_local ConnectionStream* g_current = nullptr;

/// What a client that is refused early may still send, read and dropped so that it sees the
/// answer (a close with unread bytes sends RST, which can destroy the answer in flight).
constexpr std::size_t kDrainBytes = std::size_t{16} << 20;
constexpr std::chrono::milliseconds kDrainTime{2000};
/// Buffered response bytes beyond which they are sent before the response is complete.
constexpr std::size_t kFlushBytes = std::size_t{256} << 10;

int MillisUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 60 * 60 * 1000));
}

const char* Reason(int status) {
  switch (status) {
    case 408: return "Request Timeout";
    case 413: return "Payload Too Large";
    case 431: return "Request Header Fields Too Large";
    default: return "Error";
  }
}

void IpAndPort(const sockaddr_storage& addr, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &a->sin_addr, text, sizeof(text));
    port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof(text));
    port = ntohs(a->sin6_port);
  }
  ip = text;
}

}  // namespace

// --- GuardedServer ---------------------------------------------------------------------------

GuardedServer::GuardedServer(const TeachServer::Limits& limits, std::size_t max_body_bytes)
    : limits_(limits), max_body_bytes_(max_body_bytes) {
  if (::pipe2(wake_, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const std::size_t workers = std::max<std::size_t>(limits_.workers, 1);
  new_task_queue = [workers] { return new httplib::ThreadPool(workers); };
  // httplib's default_socket_options adds SO_REUSEPORT, which lets a second server share the
  // port (and split the requests): SO_REUSEADDR alone only allows a quick restart.
  set_socket_options([](socket_t sock) {
    int yes = 1;
    (void)::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  set_tcp_nodelay(true);
}

GuardedServer::~GuardedServer() {
  for (int fd : wake_) {
    if (fd >= 0) ::close(fd);
  }
}

void GuardedServer::WidenBacklog() {
  // listen() again on a listening socket only changes its backlog (Linux, BSD).
  if (svr_sock_ != INVALID_SOCKET) (void)::listen(svr_sock_, SOMAXCONN);
}

void GuardedServer::BeginStop() {
  if (stopping_.exchange(true)) return;
  const char byte = 0;
  (void)!::write(wake_[1], &byte, 1);  // never read: the pipe stays readable for every poll
}

ConnectionStream* GuardedServer::Current() { return g_current; }

bool GuardedServer::process_and_close_socket(socket_t sock) {
  int yes = 1;
  (void)::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
  ConnectionStream strm(sock, wake_[0], limits_, max_body_bytes_);
  g_current = &strm;
  bool ok = true;
  for (std::size_t served = 0; served < limits_.requests_per_connection; ++served) {
    if (stopping_ || !strm.WaitForRequest()) break;
    strm.BeginRequest();
    bool closed = false;
    const bool last = stopping_ || served + 1 == limits_.requests_per_connection;
    ok = process_request(strm, last, closed, nullptr);
    if (!strm.Flush() || !ok || closed || strm.close_after() || strm.failed()) break;
  }
  g_current = nullptr;
  strm.Close(strm.close_after());
  return ok;
}

// --- ConnectionStream --------------------------------------------------------------------------

ConnectionStream::ConnectionStream(socket_t sock, int wake_fd, const TeachServer::Limits& limits,
                                   std::size_t max_body_bytes)
    : sock_(sock), wake_fd_(wake_fd), limits_(limits), max_body_bytes_(max_body_bytes) {}

int ConnectionStream::Wait(short events, Clock::time_point deadline) const {
  for (;;) {
    pollfd fds[2] = {{sock_, events, 0}, {wake_fd_, POLLIN, 0}};
    const int n = ::poll(fds, 2, MillisUntil(deadline));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return -1;
    if (fds[1].revents != 0) return 2;
    if (n == 0) return Clock::now() >= deadline ? 1 : 0;
    return (fds[0].revents & (events | POLLHUP | POLLERR)) != 0 ? 0 : -1;
  }
}

Clock::time_point ConnectionStream::ReadDeadline() const {
  return phase_ == Phase::kBody ? request_deadline_ : head_deadline_;
}

ssize_t ConnectionStream::Fill(Clock::time_point deadline) {
  const int w = Wait(POLLIN, deadline);
  if (w == 1 && phase_ != Phase::kIdle) {
    Refuse(408, "request-timeout",
           phase_ == Phase::kHead ? "the request's headers did not arrive in time" : "the request's body did not arrive in time");
  }
  if (w != 0) {
    failed_ = failed_ || w != 1 || phase_ != Phase::kIdle;
    return -1;
  }
  ssize_t n = 0;
  do {
    n = ::recv(sock_, in_, sizeof(in_), 0);
  } while (n < 0 && errno == EINTR);
  if (n <= 0) {
    if (n < 0) failed_ = true;
    return n;
  }
  in_pos_ = 0;
  in_len_ = static_cast<std::size_t>(n);
  return n;
}

bool ConnectionStream::WaitForRequest() {
  if (in_pos_ < in_len_) return true;  // pipelined: the next request is already here
  phase_ = Phase::kIdle;
  return Fill(Clock::now() + limits_.idle) > 0;
}

void ConnectionStream::BeginRequest() {
  const Clock::time_point now = Clock::now();
  phase_ = Phase::kHead;
  head_bytes_ = 0;
  head_lines_ = 0;
  crlf_run_ = 0;
  body_bytes_ = 0;
  body_limit_ = max_body_bytes_;
  head_deadline_ = now + limits_.head;
  request_deadline_ = now + limits_.request;
  writing_ = false;
}

bool ConnectionStream::is_readable() const {
  if (in_pos_ < in_len_) return true;
  return !failed_ && Wait(POLLIN, ReadDeadline()) == 0;
}

bool ConnectionStream::is_writable() const { return !failed_; }

bool ConnectionStream::Account(const char* data, std::size_t n) {
  std::size_t i = 0;
  if (phase_ != Phase::kBody) {
    phase_ = Phase::kHead;
    static constexpr char kEnd[] = "\r\n\r\n";
    for (; i < n && phase_ == Phase::kHead; ++i) {
      const char c = data[i];
      crlf_run_ = c == kEnd[crlf_run_] ? crlf_run_ + 1 : (c == '\r' ? 1 : 0);
      if (c == '\n') ++head_lines_;
      if (crlf_run_ == 4) phase_ = Phase::kBody;
    }
    head_bytes_ += i;
    if (head_bytes_ > limits_.max_head_bytes || head_lines_ > limits_.max_header_lines + 2) {
      Refuse(431, "headers-too-large",
             "the request's headers exceed " + std::to_string(limits_.max_head_bytes / 1024) + " KiB or " +
                 std::to_string(limits_.max_header_lines) + " fields");
      return false;
    }
  }
  body_bytes_ += n - i;
  if (body_bytes_ > body_limit_) {
    Refuse(413, "payload-too-large",
           "the request body exceeds the " + std::to_string(max_body_bytes_ >> 20) + " MiB limit");
    return false;
  }
  return true;
}

ssize_t ConnectionStream::read(char* ptr, std::size_t size) {
  if (failed_) return -1;
  if (in_pos_ == in_len_) {
    if (!out_.empty() && !Flush()) return -1;  // "100 Continue" must go out before we wait for the body
    const ssize_t n = Fill(ReadDeadline());
    if (n <= 0) return n;
  }
  const std::size_t n = std::min(size, in_len_ - in_pos_);
  if (!Account(in_ + in_pos_, n)) return -1;
  std::memcpy(ptr, in_ + in_pos_, n);
  in_pos_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t ConnectionStream::write(const char* ptr, std::size_t size) {
  // After the stream answered by itself, httplib's own (second) answer is dropped.
  if (failed_) return static_cast<ssize_t>(size);
  if (!writing_) {
    writing_ = true;
    write_deadline_ = Clock::now() + limits_.write;
  }
  out_.append(ptr, size);
  if (out_.size() >= kFlushBytes && !Flush()) return -1;
  return static_cast<ssize_t>(size);
}

bool ConnectionStream::Flush() {
  std::size_t sent = 0;
  bool ok = true;
  while (sent < out_.size()) {
    const ssize_t n = ::send(sock_, out_.data() + sent, out_.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // A full socket buffer waits for the client, until the write deadline; a stop does not cut
    // a response short (its handler already ran), so only the socket is polled here.
    pollfd fd{sock_, POLLOUT, 0};
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && ::poll(&fd, 1, MillisUntil(write_deadline_)) > 0 &&
        (fd.revents & POLLOUT) != 0) {
      continue;
    }
    ok = false;
    break;
  }
  out_.clear();
  writing_ = false;
  if (!ok) failed_ = true;
  return ok;
}

void ConnectionStream::Refuse(int status, const char* code, const std::string& message) {
  if (failed_) return;
  const std::string body =
      nlohmann::json({{"error", code}, {"message", message}, {"status", status}}).dump();
  out_.clear();
  write_deadline_ = Clock::now() + limits_.write;
  out_ += "HTTP/1.1 " + std::to_string(status) + " " + Reason(status) + "\r\n";
  out_ += "Content-Type: application/json; charset=utf-8\r\nCache-Control: no-store\r\n";
  out_ += "X-Content-Type-Options: nosniff\r\nConnection: close\r\n";
  out_ += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  (void)Flush();
  failed_ = true;
  close_after_ = true;
}

void ConnectionStream::Close(bool drain) {
  (void)Flush();
  if (drain) {
    // Half-close, then read what the client still sends (bounded) so the answer reaches it.
    ::shutdown(sock_, SHUT_WR);
    const Clock::time_point until = Clock::now() + kDrainTime;
    std::size_t dropped = 0;
    char sink[16384];
    while (dropped < kDrainBytes) {
      if (Wait(POLLIN, until) != 0) break;  // timeout, or the server stops
      const ssize_t n = ::recv(sock_, sink, sizeof(sink), 0);
      if (n <= 0) break;
      dropped += static_cast<std::size_t>(n);
    }
  }
  ::shutdown(sock_, SHUT_RDWR);
  ::close(sock_);
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (::getpeername(sock_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) IpAndPort(addr, ip, port);
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (::getsockname(sock_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) IpAndPort(addr, ip, port);
}

}  // namespace beckon::host::http
