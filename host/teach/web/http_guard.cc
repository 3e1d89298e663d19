// See http_guard.h.
#include "teach/web/http_guard.h"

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
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace beckon::host::http {

using Clock = std::chrono::steady_clock;

/// One client connection, between requests (in the reactor) or during one (on a worker).
struct Connection {
  explicit Connection(socket_t s) : sock(s) {}
  ~Connection() {
    if (sock != INVALID_SOCKET) {
      ::shutdown(sock, SHUT_RDWR);
      ::close(sock);
    }
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  socket_t sock;
  std::string in;       ///< received bytes; those before `pos` are consumed
  std::size_t pos = 0;
  std::size_t served = 0;  ///< requests answered on it
  bool draining = false;   ///< answered and half-closed: what arrives is read and dropped
  bool started = false;    ///< a byte of the next request has arrived
  Clock::time_point deadline{};          ///< idle, head or drain deadline (reactor)
  Clock::time_point request_deadline{};  ///< the whole request, from its first byte
  // The reactor's scan of the head being received (offsets into `in`).
  std::size_t scanned = 0;
  std::size_t line_start = 0;
  std::size_t lines = 0;
  int crlf_run = 0;
  std::size_t drained = 0;
};

namespace {

thread_local ConnectionStream* g_current = nullptr;

/// What a client that is refused early may still send, read and dropped so that it sees the
/// answer (a close with unread bytes sends RST, which can destroy the answer in flight).
constexpr std::size_t kDrainBytes = std::size_t{16} << 20;
constexpr std::chrono::milliseconds kDrainTime{2000};
/// Buffered response bytes beyond which they are sent before the response is complete.
constexpr std::size_t kFlushBytes = std::size_t{256} << 10;
/// httplib 0.11's own limits (CPPHTTPLIB_REQUEST_URI_MAX_LENGTH, CPPHTTPLIB_HEADER_MAX_LENGTH,
/// compiled into Debian's library), line end included: checked before httplib sees the head,
/// so that a long URL is 414 and a long field 431 (httplib answered 400), each with our code.
constexpr std::size_t kMaxRequestLine = 8192;
constexpr std::size_t kMaxFieldLine = 8192;
constexpr std::size_t kRecvBytes = 16384;

int MillisUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left + 1, 0, 60 * 60 * 1000));
}

const char* Reason(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 408: return "Request Timeout";
    case 413: return "Payload Too Large";
    case 414: return "URI Too Long";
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

/// "METHOD TARGET HTTP/1.x\r\n" in form; anything else httplib answers 400 at once, so the
/// reactor hands it over without waiting for a head that may never end.
bool LooksLikeRequestLine(const std::string& in, std::size_t start, std::size_t length) {
  const std::string_view line(in.data() + start, length);
  const std::size_t sp1 = line.find(' ');
  if (sp1 == 0 || sp1 == std::string_view::npos) return false;
  for (std::size_t i = 0; i < sp1; ++i) {
    if (line[i] < 'A' || line[i] > 'Z') return false;
  }
  const std::string_view tail = line.size() >= 11 ? line.substr(line.size() - 11) : std::string_view();
  return (tail == " HTTP/1.1\r\n" || tail == " HTTP/1.0\r\n") && line.size() > sp1 + 12;
}

/// Sends without waiting (a small answer fits an empty socket buffer); what does not fit is lost.
void SendNow(socket_t sock, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(sock, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    sent += static_cast<std::size_t>(n);
  }
}

/// What the reactor decides about the head it has so far.
struct Verdict {
  enum Kind { kMore, kDispatch, kRefuse } kind = kMore;
  int status = 0;
  const char* code = "";
  std::string message;
};

Verdict Dispatch() {
  Verdict v;
  v.kind = Verdict::kDispatch;
  return v;
}

Verdict Refusal(int status, const char* code, std::string message) {
  return Verdict{Verdict::kRefuse, status, code, std::move(message)};
}

/// Scans the newly received bytes of c's head (incrementally: a head trickled a byte at a time
/// is scanned once).
Verdict ScanHead(Connection& c, const TeachServer::Limits& limits) {
  static constexpr char kEnd[] = "\r\n\r\n";
  const auto too_large = [&limits] {
    return Refusal(431, "headers-too-large",
                   "the request's headers exceed " + std::to_string(limits.max_head_bytes / 1024) + " KiB or " +
                       std::to_string(limits.max_header_lines) + " fields");
  };
  const auto uri_too_long = [] {
    return Refusal(414, "uri-too-long", "the request line exceeds " + std::to_string(kMaxRequestLine / 1024) + " KiB");
  };
  const auto field_too_long = [] {
    return Refusal(431, "headers-too-large", "a header field exceeds " + std::to_string(kMaxFieldLine / 1024) + " KiB");
  };
  for (; c.scanned < c.in.size(); ++c.scanned) {
    const char ch = c.in[c.scanned];
    c.crlf_run = ch == kEnd[c.crlf_run] ? c.crlf_run + 1 : (ch == '\r' ? 1 : 0);
    if (ch == '\n') {
      const std::size_t length = c.scanned + 1 - c.line_start;
      if (c.lines == 0) {
        if (length > kMaxRequestLine) return uri_too_long();
        if (!LooksLikeRequestLine(c.in, c.line_start, length)) return Dispatch();
      } else if (length > kMaxFieldLine) {
        return field_too_long();
      }
      ++c.lines;
      c.line_start = c.scanned + 1;
      if (c.lines > limits.max_header_lines + 2) return too_large();
    }
    if (c.scanned + 1 - c.pos > limits.max_head_bytes) return too_large();
    if (c.crlf_run == 4) {
      ++c.scanned;
      return Dispatch();
    }
  }
  const std::size_t open_line = c.in.size() - c.line_start;
  if (c.lines == 0 && open_line > kMaxRequestLine) return uri_too_long();
  if (c.lines > 0 && open_line > kMaxFieldLine) return field_too_long();
  return Verdict{};
}

}  // namespace

/// httplib's task queue, run on the accepting thread: process_and_close_socket only hands the
/// connection to the reactor, so it returns at once. shutdown() (the end of listen) joins the
/// reactor and the workers.
class InlineQueue final : public httplib::TaskQueue {
 public:
  explicit InlineQueue(GuardedServer* server) : server_(server) {}
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override { server_->JoinThreads(); }

 private:
  GuardedServer* server_;
};

std::string ErrorResponse(int status, const char* code, const std::string& message) {
  const std::string body = nlohmann::json({{"error", code}, {"message", message}, {"status", status}}).dump();
  std::string out = "HTTP/1.1 " + std::to_string(status) + " " + Reason(status) + "\r\n";
  out += "Content-Type: application/json; charset=utf-8\r\nCache-Control: no-store\r\n";
  out += "X-Content-Type-Options: nosniff\r\nConnection: close\r\n";
  out += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  return out;
}

// --- GuardedServer ---------------------------------------------------------------------------

GuardedServer::GuardedServer(const TeachServer::Limits& limits, std::size_t max_body_bytes)
    : limits_(limits), max_body_bytes_(max_body_bytes) {
  if (::pipe2(wake_, O_CLOEXEC) != 0 || ::pipe2(notify_, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  new_task_queue = [this] { return new InlineQueue(this); };
  // httplib's default_socket_options adds SO_REUSEPORT, which lets a second server share the
  // port (and split the requests): SO_REUSEADDR alone only allows a quick restart.
  set_socket_options([](socket_t sock) {
    int yes = 1;
    (void)::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  set_tcp_nodelay(true);
}

GuardedServer::~GuardedServer() {
  JoinThreads();
  for (int fd : {wake_[0], wake_[1], notify_[0], notify_[1]}) {
    if (fd >= 0) ::close(fd);
  }
}

void GuardedServer::WidenBacklog() {
  // listen() again on a listening socket only changes its backlog (Linux, BSD).
  if (svr_sock_ != INVALID_SOCKET) (void)::listen(svr_sock_, SOMAXCONN);
}

std::string GuardedServer::BoundAddress() const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (svr_sock_ == INVALID_SOCKET || ::getsockname(svr_sock_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "";
  std::string ip;
  int port = 0;
  IpAndPort(addr, ip, port);
  return ip;
}

bool GuardedServer::BoundToLoopback() const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (svr_sock_ == INVALID_SOCKET || ::getsockname(svr_sock_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return false;
  if (addr.ss_family == AF_INET) {
    return (ntohl(reinterpret_cast<const sockaddr_in*>(&addr)->sin_addr.s_addr) >> 24) == 127;
  }
  if (addr.ss_family == AF_INET6) {
    const in6_addr& a = reinterpret_cast<const sockaddr_in6*>(&addr)->sin6_addr;
    if (IN6_IS_ADDR_LOOPBACK(&a)) return true;
    return IN6_IS_ADDR_V4MAPPED(&a) && a.s6_addr[12] == 127;
  }
  return false;
}

void GuardedServer::BeginStop() {
  if (stopping_.exchange(true)) return;
  const char byte = 0;
  (void)!::write(wake_[1], &byte, 1);  // never read: the pipe stays readable for every poll
  std::lock_guard<std::mutex> lock(mutex_);
  ready_cv_.notify_all();
}

ConnectionStream* GuardedServer::Current() { return g_current; }

void GuardedServer::StartThreads() {
  if (threads_started_) return;
  threads_started_ = true;
  reactor_ = std::thread([this] { ReactorLoop(); });
  const std::size_t n = std::max<std::size_t>(limits_.workers, 1);
  for (std::size_t i = 0; i < n; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

void GuardedServer::JoinThreads() {
  if (!threads_started_) return;
  BeginStop();
  if (reactor_.joinable()) reactor_.join();
  for (std::thread& t : workers_) {
    if (t.joinable()) t.join();
  }
  workers_.clear();
  std::lock_guard<std::mutex> lock(mutex_);
  incoming_.clear();  // closes them
  ready_.clear();
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  auto c = std::make_unique<Connection>(sock);
  if (stopping_) return false;  // c closes the socket
  int yes = 1;
  (void)::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));
  StartThreads();
  ToReactor(std::move(c));
  return true;
}

void GuardedServer::ToReactor(std::unique_ptr<Connection> c) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;  // dropped: closed
    incoming_.push_back(std::move(c));
  }
  const char byte = 0;
  (void)!::write(notify_[1], &byte, 1);  // a full pipe already wakes the reactor
}

void GuardedServer::ToWorkers(std::unique_ptr<Connection> c) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return;
  ready_.push_back(std::move(c));
  ready_cv_.notify_one();
}

void GuardedServer::ReactorLoop() {
  std::vector<std::unique_ptr<Connection>> held;
  std::vector<pollfd> fds;
  std::vector<std::unique_ptr<Connection>> arrived;
  // Half-closes after an answer the reactor gives itself (408, 414, 431), then drains.
  const auto refuse = [](Connection& c, const Verdict& v) {
    SendNow(c.sock, ErrorResponse(v.status, v.code, v.message));
    ::shutdown(c.sock, SHUT_WR);
    c.draining = true;
    c.drained = 0;
    c.deadline = Clock::now() + kDrainTime;
  };
  // Decides about a connection whose buffer grew; true if it left `held` (to a worker).
  const auto decide = [&](std::unique_ptr<Connection>& c) {
    const Verdict v = ScanHead(*c, limits_);
    if (v.kind == Verdict::kDispatch) {
      ToWorkers(std::move(c));
      return true;
    }
    if (v.kind == Verdict::kRefuse) refuse(*c, v);
    return false;
  };
  const auto start_request = [this](Connection& c, Clock::time_point now) {
    c.started = true;
    c.deadline = now + limits_.head;
    c.request_deadline = now + limits_.request;
  };
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      arrived.swap(incoming_);
    }
    const Clock::time_point now = Clock::now();
    for (std::unique_ptr<Connection>& c : arrived) {
      if (c->draining) {
        c->deadline = now + kDrainTime;
        held.push_back(std::move(c));
        continue;
      }
      c->in.erase(0, c->pos);
      c->pos = 0;
      c->scanned = 0;
      c->line_start = 0;
      c->lines = 0;
      c->crlf_run = 0;
      c->started = false;
      c->deadline = now + limits_.idle;
      if (!c->in.empty()) {  // pipelined: the next request is (partly) here
        start_request(*c, now);
        if (decide(c)) continue;
      }
      held.push_back(std::move(c));
    }
    arrived.clear();

    fds.assign({{wake_[0], POLLIN, 0}, {notify_[0], POLLIN, 0}});
    Clock::time_point next = Clock::time_point::max();
    for (const auto& c : held) {
      fds.push_back({c->sock, POLLIN, 0});
      next = std::min(next, c->deadline);
    }
    const int timeout = next == Clock::time_point::max() ? -1 : MillisUntil(next);
    const int n = ::poll(fds.data(), fds.size(), timeout);
    if (n < 0 && errno != EINTR) break;
    if (stopping_ || (n > 0 && fds[0].revents != 0)) break;
    if (n > 0 && fds[1].revents != 0) {
      char sink[256];
      while (::read(notify_[0], sink, sizeof(sink)) > 0) {
      }
    }
    const Clock::time_point after = Clock::now();
    for (std::size_t i = 0; i < held.size(); ++i) {
      std::unique_ptr<Connection>& c = held[i];
      if (n > 0 && fds[i + 2].revents != 0) {
        char chunk[kRecvBytes];
        const ssize_t got = ::recv(c->sock, chunk, sizeof(chunk), MSG_DONTWAIT);
        if (got < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
        if (got <= 0) {  // the client is gone (or done, while draining)
          c.reset();
          continue;
        }
        if (c->draining) {
          c->drained += static_cast<std::size_t>(got);
          if (c->drained >= kDrainBytes) c.reset();
          continue;
        }
        if (!c->started) start_request(*c, after);
        c->in.append(chunk, static_cast<std::size_t>(got));
        if (decide(c)) continue;
      }
      if (after >= c->deadline) {
        if (c->draining || !c->started) {
          c.reset();  // drained long enough, or idle: closed without an answer
        } else {
          refuse(*c, Refusal(408, "request-timeout", "the request's headers did not arrive in time"));
        }
      }
    }
    held.erase(std::remove(held.begin(), held.end(), nullptr), held.end());
  }
  held.clear();  // stopping: every idle, half-sent and draining connection closes now
}

void GuardedServer::WorkerLoop() {
  for (;;) {
    std::unique_ptr<Connection> c;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_cv_.wait(lock, [this] { return stopping_ || !ready_.empty(); });
      if (stopping_) return;  // queued connections are closed by JoinThreads
      c = std::move(ready_.front());
      ready_.pop_front();
    }
    Serve(std::move(c));
  }
}

void GuardedServer::Serve(std::unique_ptr<Connection> c) {
  ConnectionStream strm(*c, wake_[0], limits_, max_body_bytes_);
  g_current = &strm;
  bool closed = false;
  const bool last = stopping_ || c->served + 1 >= limits_.requests_per_connection;
  const bool ok = process_request(strm, last, closed, nullptr);
  g_current = nullptr;
  const bool sent = strm.Flush();
  ++c->served;
  if (stopping_ || !sent) return;  // c closes
  if (strm.close_after()) {
    // Half-close, then read what the client still sends (bounded) so the answer reaches it.
    ::shutdown(c->sock, SHUT_WR);
    c->draining = true;
    c->drained = 0;
    ToReactor(std::move(c));
    return;
  }
  if (!ok || closed || last || strm.failed()) return;
  ToReactor(std::move(c));
}

// --- ConnectionStream --------------------------------------------------------------------------

ConnectionStream::ConnectionStream(Connection& conn, int wake_fd, const TeachServer::Limits& limits,
                                   std::size_t max_body_bytes)
    : conn_(conn), wake_fd_(wake_fd), limits_(limits), max_body_bytes_(max_body_bytes), body_limit_(max_body_bytes) {}

socket_t ConnectionStream::socket() const { return conn_.sock; }

int ConnectionStream::Wait(short events, Clock::time_point deadline) const {
  for (;;) {
    pollfd fds[2] = {{conn_.sock, events, 0}, {wake_fd_, POLLIN, 0}};
    const int n = ::poll(fds, 2, MillisUntil(deadline));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return -1;
    if (fds[1].revents != 0) return 2;
    if (n == 0) {
      if (Clock::now() >= deadline) return 1;
      continue;
    }
    return (fds[0].revents & (events | POLLHUP | POLLERR)) != 0 ? 0 : -1;
  }
}

ssize_t ConnectionStream::Fill() {
  const int w = Wait(POLLIN, conn_.request_deadline);
  if (w == 1) {
    Refuse(408, "request-timeout",
           phase_ == Phase::kHead ? "the request's headers did not arrive in time" : "the request's body did not arrive in time");
  }
  if (w != 0) {
    failed_ = true;
    return -1;
  }
  char chunk[kRecvBytes];
  ssize_t n = 0;
  do {
    n = ::recv(conn_.sock, chunk, sizeof(chunk), 0);
  } while (n < 0 && errno == EINTR);
  if (n <= 0) {
    if (n < 0) failed_ = true;
    return n;
  }
  conn_.in.assign(chunk, static_cast<std::size_t>(n));
  conn_.pos = 0;
  return n;
}

bool ConnectionStream::is_readable() const {
  if (phase_ == Phase::kBody && no_body_) return true;  // read() answers "end" at once
  if (conn_.pos < conn_.in.size()) return true;
  return !failed_ && Wait(POLLIN, conn_.request_deadline) == 0;
}

bool ConnectionStream::is_writable() const { return !failed_; }

bool ConnectionStream::Account(const char* data, std::size_t n) {
  std::size_t i = 0;
  if (phase_ == Phase::kHead) {
    // The reactor checked the head's limits; here only its end is found.
    static constexpr char kEnd[] = "\r\n\r\n";
    for (; i < n && phase_ == Phase::kHead; ++i) {
      const char c = data[i];
      crlf_run_ = c == kEnd[crlf_run_] ? crlf_run_ + 1 : (c == '\r' ? 1 : 0);
      if (crlf_run_ == 4) phase_ = Phase::kBody;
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
  if (phase_ == Phase::kBody && no_body_) return 0;  // the body is empty: it ends here
  if (conn_.pos == conn_.in.size()) {
    if (!out_.empty() && !Flush()) return -1;  // "100 Continue" must go out before we wait for the body
    const ssize_t n = Fill();
    if (n <= 0) return n;
  }
  const std::size_t n = std::min(size, conn_.in.size() - conn_.pos);
  // Byte by byte in the head (httplib reads lines so), so the head's end is found exactly.
  if (!Account(conn_.in.data() + conn_.pos, n)) return -1;
  std::memcpy(ptr, conn_.in.data() + conn_.pos, n);
  conn_.pos += n;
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
    const ssize_t n = ::send(conn_.sock, out_.data() + sent, out_.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // A full socket buffer waits for the client, until the write deadline; a stop does not cut
    // a response short (its handler already ran), so only the socket is polled here.
    pollfd fd{conn_.sock, POLLOUT, 0};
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
  out_ = ErrorResponse(status, code, message);
  write_deadline_ = Clock::now() + limits_.write;
  (void)Flush();
  failed_ = true;
  close_after_ = true;
}

void ConnectionStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (::getpeername(conn_.sock, reinterpret_cast<sockaddr*>(&addr), &len) == 0) IpAndPort(addr, ip, port);
}

void ConnectionStream::get_local_ip_and_port(std::string& ip, int& port) const {
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  if (::getsockname(conn_.sock, reinterpret_cast<sockaddr*>(&addr), &len) == 0) IpAndPort(addr, ip, port);
}

}  // namespace beckon::host::http
