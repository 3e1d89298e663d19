#pragma once
// A cpp-httplib server that a slow or hostile client cannot stall or flood (issues 12 and 24).
// Debian's cpp-httplib 0.11 is a compiled library: it gives every connection a worker of its
// thread pool for as long as the connection is open (an idle keep-alive connection for 2 s, a
// half-sent head for its whole read timeout), its read timeout is per recv (a byte every 2 s
// keeps a worker forever), it reads chunked bodies and header lines without limit, its listen
// backlog is 5 and its default socket options set SO_REUSEPORT. This subclass keeps httplib's
// parser and routing (process_request) and owns the connection around it:
//
// - a reactor thread (one poll over every connection) holds idle connections and heads that are
//   still arriving; a connection goes to one of the `workers` threads only once its request
//   head is complete (or its request line is malformed), and goes back to the reactor after
//   the response. So idle and half-sent connections cost a file descriptor, not a worker: 500
//   of them do not delay anyone (before, more than 64 queued everyone behind them);
// - the reactor enforces the idle and head deadlines (408), the head limits (431: the whole head,
//   the number of fields, one field line; 414: the request line) and drains a refused client
//   (bounded) so that it can read its answer;
// - one ConnectionStream per request on a worker: buffered reads with the request deadline, a
//   body limit for chunked and length-less bodies (413), buffered writes sent once per response
//   (with TCP_NODELAY: no 40 ms Nagle/delayed-ACK stall on keep-alive), and a stop pipe that
//   wakes every waiting connection at once;
// - SO_REUSEADDR without SO_REUSEPORT (a second server on the port fails to bind), and a
//   listen backlog of SOMAXCONN.
//
// Internal to beckon_host; only teach_server.cc uses it. Include after every Eigen header
// (httplib.h pulls in <resolv.h>, whose `_res` macro clashes with Eigen).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "teach/teach.h"

#include <httplib.h>

namespace beckon::host::http {

class ConnectionStream;
struct Connection;

class GuardedServer : public httplib::Server {
 public:
  GuardedServer(const TeachServer::Limits& limits, std::size_t max_body_bytes);
  ~GuardedServer() override;
  GuardedServer(const GuardedServer&) = delete;
  GuardedServer& operator=(const GuardedServer&) = delete;

  /// Raises the listen backlog after a successful bind (httplib's is 5).
  void WidenBacklog();
  /// The numeric address the listening socket is bound to ("127.0.0.1", "::1"; "" unbound).
  std::string BoundAddress() const;
  /// Whether that address is a loopback one (127.0.0.0/8, ::1, ::ffff:127.0.0.0/104).
  bool BoundToLoopback() const;
  /// Wakes every connection: idle and half-received requests are closed at once; handlers
  /// that run finish and their responses are sent. Then call stop().
  void BeginStop();

  /// Called from a pre-routing handler on the worker's thread: the connection of the request
  /// being routed (nullptr outside a connection).
  static ConnectionStream* Current();

 private:
  friend class InlineQueue;
  bool process_and_close_socket(socket_t sock) override;
  void StartThreads();
  void JoinThreads();
  /// Hands a connection to the reactor (new, after a response, or to be drained).
  void ToReactor(std::unique_ptr<Connection> c);
  void ToWorkers(std::unique_ptr<Connection> c);
  void ReactorLoop();
  void WorkerLoop();
  /// Serves the complete request at the front of c's buffer, then hands c back to the reactor
  /// (keep-alive, or to be drained) or closes it.
  void Serve(std::unique_ptr<Connection> c);

  TeachServer::Limits limits_;
  std::size_t max_body_bytes_;
  std::atomic<bool> stopping_{false};
  int wake_[2] = {-1, -1};    ///< a pipe; its read end is readable once stopping
  int notify_[2] = {-1, -1};  ///< a pipe; a byte tells the reactor that `incoming_` grew
  std::mutex mutex_;
  std::vector<std::unique_ptr<Connection>> incoming_;  ///< for the reactor
  std::deque<std::unique_ptr<Connection>> ready_;      ///< for the workers
  std::condition_variable ready_cv_;
  std::thread reactor_;
  std::vector<std::thread> workers_;
  bool threads_started_ = false;
};

/// One request of a connection, on a worker (see above). Public for the pre-routing handler,
/// which sets the body limit of the request it sees and can ask for the connection to close
/// after it.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(Connection& conn, int wake_fd, const TeachServer::Limits& limits, std::size_t max_body_bytes);

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, std::size_t size) override;
  ssize_t write(const char* ptr, std::size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override;

  /// Sends what is buffered. False if the peer is gone or too slow.
  bool Flush();
  /// The body of the current request may have at most this many bytes on the wire.
  void LimitBody(std::size_t bytes) { body_limit_ = bytes; }
  /// The request has neither Content-Length nor Transfer-Encoding: its body is empty (RFC 9112
  /// §6.3), so a read of the body ends at once instead of waiting for the connection to close.
  void NoBody() { no_body_ = true; }
  /// Closes the connection after the current response (and drains what the client still sends,
  /// so it can read that response).
  void CloseAfterResponse() { close_after_ = true; }
  bool close_after() const { return close_after_; }
  /// The stream answered by itself (408 / 413 / 431) or the peer broke: stop.
  bool failed() const { return failed_; }

 private:
  enum class Phase { kHead, kBody };
  /// Waits for `events` on the socket until `deadline`; 0 ready, 1 timeout, 2 stop, -1 error.
  int Wait(short events, std::chrono::steady_clock::time_point deadline) const;
  /// Reads more bytes into the buffer: >0 read, 0 end of stream, -1 error / timeout / stop.
  ssize_t Fill();
  /// Counts bytes handed to httplib; false (after answering) when a limit is crossed.
  bool Account(const char* data, std::size_t n);
  /// Answers with a JSON error and Connection: close, then fails the stream.
  void Refuse(int status, const char* code, const std::string& message);

  Connection& conn_;
  int wake_fd_;
  const TeachServer::Limits& limits_;
  std::size_t max_body_bytes_;
  std::string out_;
  Phase phase_ = Phase::kHead;
  int crlf_run_ = 0;  ///< how much of "\r\n\r\n" the head ends with
  std::size_t body_bytes_ = 0;
  std::size_t body_limit_ = 0;
  std::chrono::steady_clock::time_point write_deadline_{};
  bool writing_ = false;
  bool no_body_ = false;
  bool close_after_ = false;
  bool failed_ = false;
};

/// Sends a complete JSON error response (status line to body, Connection: close) on a socket
/// without waiting; used where httplib is not involved. Exposed for the reactor.
std::string ErrorResponse(int status, const char* code, const std::string& message);

}  // namespace beckon::host::http
