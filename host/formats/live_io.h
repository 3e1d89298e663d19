#pragma once
// Byte streams for live input and output: stdin/stdout ("-"), a file, or a loopback TCP
// socket ("tcp://127.0.0.1:PORT"). The consumer of frames listens (so `beckon spot --stream`
// and `teach --stream` are reachable only from this machine unless asked), the producer
// (`beckon play`, a sensor bridge) connects.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace beckon::host {

struct Endpoint {
  enum class Kind : std::uint8_t { kStdio, kFile, kTcp } kind = Kind::kStdio;
  std::string path;           ///< kFile
  std::string host = "127.0.0.1";  ///< kTcp
  int port = 0;               ///< kTcp
  std::string text;           ///< as given
};
/// "-", "tcp://HOST:PORT" or (when files are allowed) a path. Throws std::invalid_argument
/// with what is accepted. A TCP host other than 127.0.0.1 / localhost needs allow_remote.
Endpoint ParseEndpoint(const std::string& text, bool allow_file, bool allow_remote);

/// Reads lines from stdin or from connections accepted on a listening loopback socket.
class LineSource {
 public:
  enum class Event : std::uint8_t {
    kLine,          ///< *line holds one line (without its end)
    kTooLong,       ///< a line exceeded max_line bytes; it was skipped to its end
    kStall,         ///< nothing arrived for the stall time (the stream is still open)
    kDisconnected,  ///< the peer closed or reset mid-stream (a partial line is dropped, *line holds it)
    kConnected,     ///< a (new) peer connected (TCP)
    kEnd,           ///< stdin ended, or stop() was called
    kIdle,          ///< a TCP peer sent no line for the idle time: it was disconnected (as kDisconnected)
  };
  /// Listens on the endpoint (TCP) or wraps stdin. Throws std::runtime_error if it cannot.
  /// `idle` > 0: a TCP peer that sends no complete line for this long (from its connection or
  /// its last line) is disconnected, so that the next peer (the real sensor) gets the slot.
  LineSource(const Endpoint& endpoint, std::size_t max_line, std::chrono::milliseconds stall,
             std::chrono::milliseconds idle = std::chrono::milliseconds(0));
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;
  /// Blocks until something happens. After kDisconnected a TCP source accepts the next peer.
  Event Next(std::string* line);
  /// The port actually listened on (for port 0).
  int port() const { return port_; }
  /// The idle time of a TCP peer (0: none).
  std::chrono::milliseconds idle() const { return idle_; }
  /// After kDisconnected: the bytes of the partial line that was dropped (0: none), and
  /// whether it was already longer than max_line (its bytes were skipped, not kept).
  std::size_t partial_bytes() const { return partial_bytes_; }
  bool partial_too_long() const { return partial_too_long_; }

 private:
  bool Fill();  // reads more bytes into buf_; false on EOF/error
  Event Drop(Event why, std::string* line);  // the peer's end: its partial line kept for partial_bytes()
  int listen_fd_ = -1;
  int fd_ = -1;
  int port_ = 0;
  bool tcp_ = false;
  bool skipping_ = false;
  bool ended_ = false;
  std::size_t skipped_bytes_ = 0;  ///< of the over-long line being skipped
  std::size_t partial_bytes_ = 0;
  bool partial_too_long_ = false;
  std::size_t max_line_;
  std::chrono::milliseconds stall_;
  std::chrono::milliseconds idle_;
  std::chrono::steady_clock::time_point active_at_;  ///< the peer's connection or last line
  std::string buf_;
};

/// Writes lines to stdout, a file, or a TCP peer it connects to (retrying for `connect_wait`).
class LineSink {
 public:
  LineSink(const Endpoint& endpoint, std::chrono::milliseconds connect_wait);
  ~LineSink();
  LineSink(const LineSink&) = delete;
  LineSink& operator=(const LineSink&) = delete;
  /// Writes text (which should end with '\n'); false if the peer went away.
  bool Write(const std::string& text);

 private:
  int fd_ = -1;
  bool owned_ = false;
};

}  // namespace beckon::host
