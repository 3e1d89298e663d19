#pragma once
// A cpp-httplib server that a slow or hostile client cannot stall or flood (issue 12). Debian's
// cpp-httplib 0.11 is a compiled library: its read timeout is per recv (a byte every 2 s keeps a
// worker forever), it reads chunked bodies and header lines without limit, its listen backlog is
// 5 and its default socket options set SO_REUSEPORT. This subclass keeps httplib's parser and
// routing (process_request) and owns the connection around it:
//
// - one ConnectionStream per connection: buffered reads with deadlines (idle, head, request),
//   head size and header-line limits (431), a body limit for chunked and length-less bodies
//   (413), buffered writes sent once per response (with TCP_NODELAY: no 40 ms Nagle/delayed-ACK
//   stall on keep-alive), and a stop pipe that wakes every waiting connection at once;
// - SO_REUSEADDR without SO_REUSEPORT (a second server on the port fails to bind), and a
//   listen backlog of SOMAXCONN.
//
// Internal to beckon_host; only teach_server.cc uses it. Include after every Eigen header
// (httplib.h pulls in <resolv.h>, whose `_res` macro clashes with Eigen).
#include <atomic>
#include <cstddef>
#include <string>

#include "beckon/host/teach.h"

#include <httplib.h>

namespace beckon::host::http {

class ConnectionStream;

class GuardedServer : public httplib::Server {
 public:
  GuardedServer(const TeachServer::Limits& limits, std::size_t max_body_bytes);
  ~GuardedServer() override;
  GuardedServer(const GuardedServer&) = delete;
  GuardedServer& operator=(const GuardedServer&) = delete;

  /// Raises the listen backlog after a successful bind (httplib's is 5).
  void WidenBacklog();
  /// Wakes every connection: idle and half-received requests are closed at once; handlers
  /// that run finish and their responses are sent. Then call stop().
  void BeginStop();

  /// Called from a pre-routing handler on the worker's thread: the connection of the request
  /// being routed (nullptr outside a connection).
  static ConnectionStream* Current();

 private:
  bool process_and_close_socket(socket_t sock) override;

  TeachServer::Limits limits_;
  std::size_t max_body_bytes_;
  std::atomic<bool> stopping_{false};
  int wake_[2] = {-1, -1};  ///< a pipe; its read end is readable once stopping
};

/// The connection of one worker (see above). Public for the pre-routing handler, which sets the
/// body limit of the request it sees and can ask for the connection to close after it.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(socket_t sock, int wake_fd, const TeachServer::Limits& limits, std::size_t max_body_bytes);

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, std::size_t size) override;
  ssize_t write(const char* ptr, std::size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return sock_; }

  /// Waits (at most limits.idle) for the first byte of the next request. False on timeout,
  /// end of stream, an error, or stop.
  bool WaitForRequest();
  /// Starts the deadlines and counters of a request whose first byte is here.
  void BeginRequest();
  /// Sends what is buffered. False if the peer is gone or too slow.
  bool Flush();
  /// The body of the current request may have at most this many bytes on the wire.
  void LimitBody(std::size_t bytes) { body_limit_ = bytes; }
  /// Closes the connection after the current response (and drains what the client still sends,
  /// so it can read that response).
  void CloseAfterResponse() { close_after_ = true; }
  bool close_after() const { return close_after_; }
  /// The stream answered by itself (408 / 413 / 431) or the peer broke: stop.
  bool failed() const { return failed_; }
  /// Shuts the connection down; `drain` reads (and drops) what the client is still sending.
  void Close(bool drain);

 private:
  enum class Phase { kIdle, kHead, kBody };
  /// Waits for `events` on the socket until `deadline`; 0 ready, 1 timeout, 2 stop, -1 error.
  int Wait(short events, std::chrono::steady_clock::time_point deadline) const;
  /// Reads more bytes into the buffer: >0 read, 0 end of stream, -1 error / timeout / stop.
  ssize_t Fill(std::chrono::steady_clock::time_point deadline);
  /// Counts bytes handed to httplib; false (after answering) when a limit is crossed.
  bool Account(const char* data, std::size_t n);
  /// Answers with a JSON error and Connection: close, then fails the stream.
  void Refuse(int status, const char* code, const std::string& message);
  std::chrono::steady_clock::time_point ReadDeadline() const;

  socket_t sock_;
  int wake_fd_;
  const TeachServer::Limits& limits_;
  std::size_t max_body_bytes_;
  char in_[16384];
  std::size_t in_pos_ = 0;
  std::size_t in_len_ = 0;
  std::string out_;
  Phase phase_ = Phase::kIdle;
  std::size_t head_bytes_ = 0;
  std::size_t head_lines_ = 0;
  int crlf_run_ = 0;  ///< how much of "\r\n\r\n" the head ends with
  std::size_t body_bytes_ = 0;
  std::size_t body_limit_ = 0;
  std::chrono::steady_clock::time_point head_deadline_{};
  std::chrono::steady_clock::time_point request_deadline_{};
  std::chrono::steady_clock::time_point write_deadline_{};
  bool writing_ = false;
  bool close_after_ = false;
  bool failed_ = false;
};

}  // namespace beckon::host::http
