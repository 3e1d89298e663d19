// The local HTTP server of `beckon teach` (cpp-httplib): the compiled-in page and the JSON API
// of docs/teach.md. Every failure is a 4xx / 5xx with a JSON body {error, message, status};
// the server keeps serving after any of them.
#include <algorithm>
#include <cctype>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "teach/teach.h"
#include "teach/web/web_assets.h"

// After every Eigen header: glibc's <resolv.h>, which httplib.h includes, defines a macro `_res`
// that Eigen uses as a parameter name.
#include "teach/web/http_guard.h"

#include <arpa/inet.h>

namespace beckon::host {

namespace {

using httplib::Request;
using httplib::Response;
using nlohmann::json;

void SendBody(Response& res, int status, const std::string& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body, "application/json; charset=utf-8");
}

void SendJson(Response& res, int status, const json& body) { SendBody(res, status, body.dump()); }

/// A call that changed the session: its answer with the state, serialised once.
json SendAnswer(Response& res, const TeachAnswer& answer) {
  SendBody(res, 200, answer.Text());
  return nullptr;
}

void SendError(Response& res, int status, const std::string& code, const std::string& message) {
  SendJson(res, status, {{"error", code}, {"message", message}, {"status", status}});
  // After a malformed request the rest of the connection cannot be trusted to be framed as the
  // client meant (one garbage request was answered 8 times): answer, then close (issue 24).
  if (status == 400) {
    if (http::ConnectionStream* conn = http::GuardedServer::Current()) conn->CloseAfterResponse();
    if (!res.has_header("Connection")) res.set_header("Connection", "close");
  }
}

/// At most 40 characters of something a client sent, for an error message.
std::string Shown(std::string text) {
  constexpr std::size_t kMax = 40;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// What a route accepts as its body.
enum class Body {
  kNone,          ///< GET: ignored
  kJson,          ///< a JSON object (Content-Type: application/json), required
  kOptionalJson,  ///< a JSON object or nothing (Content-Type: application/json)
  kBinary,        ///< raw bytes (Content-Type: application/octet-stream)
  kBinaryOrJson,  ///< raw bytes, or an empty / {} JSON body
};

/// The media type of a request, lower case, without parameters ("" if none).
std::string MediaType(const Request& req) {
  std::string type = Lower(req.get_header_value("Content-Type"));
  const std::size_t semi = type.find(';');
  if (semi != std::string::npos) type.resize(semi);
  while (!type.empty() && type.back() == ' ') type.pop_back();
  return type;
}

/// Parses the JSON body of a request; TeachError on anything but an object (or an empty body
/// when it is optional).
json ParseJsonBody(const Request& req, bool optional) {
  if (req.body.size() > TeachServer::kMaxJsonBytes) {
    throw TeachError(413, "payload-too-large", "a JSON body is limited to 64 KiB");
  }
  if (req.body.find_first_not_of(" \t\r\n") == std::string::npos) {
    if (optional) return json::object();
    throw TeachError(400, "bad-json", "the body is empty: send a JSON object (see docs/teach.md)");
  }
  json body = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) throw TeachError(400, "bad-json", "the body is not valid JSON");
  if (!body.is_object()) throw TeachError(400, "bad-json", "the body must be a JSON object");
  return body;
}

/// "[::1]" for an IPv6 literal, the name otherwise: how a Host header writes it.
std::string HostForm(const std::string& host) {
  return host.find(':') != std::string::npos && host.front() != '[' ? "[" + host + "]" : host;
}

struct Route {
  std::string path;
  std::string method;  ///< the one method it answers
  Body body;
  std::function<json(const Request&, Response&)> handler;
  std::string summary;
};

}  // namespace

struct TeachServer::Impl {
  Impl(TeachSession& s, const Limits& l) : session(s), limits(l), server(limits, kMaxBodyBytes) {}
  TeachSession& session;
  Limits limits;
  http::GuardedServer server;
  std::thread thread;
  std::string host;
  std::string address;  ///< the numeric address the socket is bound to
  int port = 0;
  bool loopback = true;
  bool bound = false;
  std::vector<std::string> allowed;  ///< Host values answered on loopback (lower case, with the port)
  std::vector<std::string> extra_names;
  std::atomic<bool> finished{false};
  std::vector<Route> routes;  ///< registered once, never changed (the handlers point into it)
  json route_list = json::array();

  /// The Host values the DNS-rebinding guard answers: the exact loopback literals, the bound
  /// address (as given and as bound) and the names allowed explicitly, each with the served port
  /// (bare on port 80).
  void ListAllowedHosts() {
    allowed.clear();
    std::vector<std::string> names = {"127.0.0.1", "localhost", "[::1]", HostForm(Lower(address))};
    if (!host.empty()) names.push_back(HostForm(Lower(host)));
    for (const std::string& n : extra_names) {
      if (!n.empty()) names.push_back(HostForm(Lower(n)));
    }
    for (const std::string& n : names) {
      allowed.push_back(n + ":" + std::to_string(port));
      if (port == 80) allowed.push_back(n);
    }
  }

  /// HTTP/1.1 requires Host; served on loopback, only the allowed Host values are answered (a
  /// page on another name that resolves to 127.0.0.1, DNS rebinding, is refused).
  void CheckHost(const Request& req) const {
    if (!req.has_header("Host")) {
      if (req.version == "HTTP/1.1") throw TeachError(400, "bad-request", "an HTTP/1.1 request needs a Host header");
      return;
    }
    // RFC 9112 §3.2: more than one Host field is answered 400 (which one would be checked?).
    if (req.get_header_value_count("Host") > 1) throw TeachError(400, "bad-request", "the request has more than one Host header");
    if (!loopback) return;
    const std::string name = Lower(req.get_header_value("Host"));
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw TeachError(403, "forbidden-host",
                       "this server answers only requests addressed to " + allowed.front() + " (or localhost, [::1])");
    }
  }

  /// Before the body is read: refuse a declared body over the limit at once, and bound a
  /// chunked or length-less one on the wire (httplib 0.11 bounds neither).
  void CheckDeclaredBody(const Request& req, Response& res) const {
    http::ConnectionStream* conn = http::GuardedServer::Current();
    if (!req.has_header("Content-Length")) {
      if (conn != nullptr) {
        // Neither Content-Length nor Transfer-Encoding: the body is empty (RFC 9112 §6.3), not
        // "until the connection closes" (httplib waited for that, then answered 408).
        if (req.has_header("Transfer-Encoding")) {
          conn->LimitBody(kMaxBodyBytes + kMaxChunkFraming);
        } else {
          conn->NoBody();
        }
      }
      return;
    }
    // Two different lengths: the framing is ambiguous (RFC 9112 §6.3 says to refuse it); httplib
    // took the first. The same value repeated is one length.
    const std::string text = req.get_header_value("Content-Length");
    for (std::size_t i = 1; i < req.get_header_value_count("Content-Length"); ++i) {
      if (req.get_header_value("Content-Length", i) != text) {
        if (conn != nullptr) conn->CloseAfterResponse();
        throw TeachError(400, "bad-request", "the request has two different Content-Length headers");
      }
    }
    const bool digits = !text.empty() && text.size() <= 15 && text.find_first_not_of("0123456789") == std::string::npos;
    const std::size_t length = digits ? static_cast<std::size_t>(std::stoull(text)) : 0;
    if (!digits || length > kMaxBodyBytes) {
      if (conn != nullptr) conn->CloseAfterResponse();
      res.set_header("Connection", "close");
      if (!digits) throw TeachError(400, "bad-request", "Content-Length is not a number");
      throw TeachError(413, "payload-too-large", "the request body exceeds the 8 MiB limit");
    }
    if (conn != nullptr) conn->LimitBody(length);
  }

  /// Chunk-size lines and trailers around an 8 MiB chunked body, on the wire.
  static constexpr std::size_t kMaxChunkFraming = 64U << 10U;

  void CheckBody(const Request& req, Body body) const {
    if (body == Body::kNone) return;
    const std::string type = MediaType(req);
    // A cross-site page can POST only form types (or none) without a preflight this server never
    // grants: requiring JSON or octet-stream keeps other sites from driving the session.
    const bool json_type = type == "application/json";
    const bool binary_type = type == "application/octet-stream";
    const bool ok = ((body == Body::kJson || body == Body::kOptionalJson) && json_type) ||
                    (body == Body::kBinary && binary_type) || (body == Body::kBinaryOrJson && (json_type || binary_type));
    if (!ok) {
      const char* want = body == Body::kBinary         ? "application/octet-stream"
                         : body == Body::kBinaryOrJson ? "application/octet-stream or application/json"
                                                       : "application/json";
      throw TeachError(415, "unsupported-media-type",
                       std::string("send the body with Content-Type: ") + want + (type.empty() ? "" : " (got " + type + ")"));
    }
  }

  void Register(const std::vector<Route>& table) {
    // One regex per path; every method on it is answered (405 for the ones it does not take).
    std::vector<std::string> paths;
    for (const Route& r : table) {
      if (std::find(paths.begin(), paths.end(), r.path) == paths.end()) paths.push_back(r.path);
    }
    for (const std::string& path : paths) {
      std::vector<const Route*> of;
      std::string allow;
      for (const Route& r : table) {
        if (r.path != path) continue;
        of.push_back(&r);
        allow += (allow.empty() ? "" : ", ") + r.method;
      }
      auto dispatch = [this, of, allow](const std::string& method) {
        return [this, of, allow, method](const Request& req, Response& res) {
          try {
            if (req.body.size() > kMaxBodyBytes) {  // a chunked body within the framing allowance
              throw TeachError(413, "payload-too-large", "the request body exceeds the 8 MiB limit");
            }
            const Route* route = nullptr;
            for (const Route* r : of) {
              if (r->method == method) route = r;
            }
            if (route == nullptr) {
              res.set_header("Allow", allow);
              throw TeachError(405, "method-not-allowed", req.path + " takes " + allow + ", not " + method);
            }
            CheckBody(req, route->body);
            json out = route->handler(req, res);
            if (!out.is_null()) SendJson(res, 200, out);
          } catch (const TeachError& e) {
            SendError(res, e.http_status(), e.code(), e.what());
          } catch (const std::exception& e) {
            SendError(res, 500, "internal", e.what());
          }
        };
      };
      std::string pattern;  // httplib patterns are regular expressions: escape the dots
      for (char c : path) {
        if (c == '.') pattern += '\\';
        pattern += c;
      }
      server.Get(pattern, dispatch("GET"));
      server.Post(pattern, dispatch("POST"));
      server.Put(pattern, dispatch("PUT"));
      server.Patch(pattern, dispatch("PATCH"));
      server.Delete(pattern, dispatch("DELETE"));
    }
  }
};

namespace {

std::optional<Gesture> GestureFromJson(const json& v, const Vocabulary& vocabulary) {
  if (v.is_string()) return ParseGesture(v.get<std::string>(), vocabulary);
  return std::nullopt;
}

// "come_closer, go_away or stop": the vocabulary's keys for a message.
std::string KeysInWords(const Vocabulary& vocabulary) {
  std::string out;
  for (std::size_t g = 0; g < vocabulary.size(); ++g) {
    if (g > 0) out += g + 1 == vocabulary.size() ? " or " : ", ";
    out += vocabulary.Key(static_cast<Gesture>(g));
  }
  return out;
}

void ServeAsset(Response& res, const web::Asset& a) {
  res.status = 200;
  res.set_header("Cache-Control", "no-cache");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; "
                 "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'");
  res.set_content(reinterpret_cast<const char*>(a.data), a.size, a.content_type);
}

}  // namespace

TeachServer::TeachServer(TeachSession& session, const Limits& limits)
    : impl_(std::make_unique<Impl>(session, limits)) {
  httplib::Server& svr = impl_->server;
  TeachSession* sp = &impl_->session;
  Impl* impl = impl_.get();
  // Timeouts, workers and socket options are the GuardedServer's (http_guard.h).
  svr.set_payload_max_length(kMaxBodyBytes);
  svr.set_keep_alive_max_count(limits.requests_per_connection);
  svr.set_keep_alive_timeout(std::max<time_t>(1, static_cast<time_t>(limits.idle.count() / 1000)));
  // Every answer, errors and assets included: never let a browser guess another type.
  svr.set_default_headers({{"X-Content-Type-Options", "nosniff"}});
  // Before routing, and before any body is read: the Host guard and the body limits.
  // Expect: 100-continue is answered before routing: the same checks first, so that a refused
  // request (a 1 GB body, a foreign Host) gets its error at once, not "100 Continue" first.
  svr.set_expect_100_continue_handler([impl](const Request& req, Response& res) {
    try {
      impl->CheckHost(req);
      impl->CheckDeclaredBody(req, res);
    } catch (const TeachError& e) {
      SendError(res, e.http_status(), e.code(), e.what());
      if (http::ConnectionStream* conn = http::GuardedServer::Current()) conn->CloseAfterResponse();
      if (!res.has_header("Connection")) res.set_header("Connection", "close");
      return e.http_status();
    }
    return 100;
  });
  svr.set_pre_routing_handler([impl](const Request& req, Response& res) {
    try {
      impl->CheckHost(req);
      impl->CheckDeclaredBody(req, res);
    } catch (const TeachError& e) {
      SendError(res, e.http_status(), e.code(), e.what());
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  std::vector<Route>& routes = impl_->routes;
  auto add = [&routes](std::string method, std::string path, Body body, std::string summary,
                       std::function<json(const Request&, Response&)> fn) {
    routes.push_back(Route{std::move(path), std::move(method), body, std::move(fn), std::move(summary)});
  };

  // --- the page ---------------------------------------------------------------------------------
  for (std::size_t i = 0; i < web::kAssetCount; ++i) {
    const web::Asset* a = &web::kAssets[i];
    const std::string path = a->path;
    auto serve = [a](const Request&, Response& res) -> json {
      ServeAsset(res, *a);
      return nullptr;
    };
    if (path == "/index.html") add("GET", "/", Body::kNone, "the teaching page", serve);
    add("GET", path, Body::kNone, "page asset", serve);
  }

  // --- the API ------------------------------------------------------------------------------------
  add("GET", "/api", Body::kNone, "this list of routes", [impl](const Request&, Response&) -> json {
    return {{"routes", impl->route_list}, {"docs", "docs/teach.md"}};
  });
  add("GET", "/api/constants", Body::kNone, "the world, the gestures and the person's eye: fixed while serving",
      [sp](const Request&, Response&) -> json { return TeachConstants(sp->vocabulary()); });
  add("GET", "/api/state", Body::kNone, "everything the page shows", [sp](const Request&, Response& res) -> json {
    // Polling pages ask far more often than the state changes: the session keeps the text.
    SendBody(res, 200, *sp->StateText());
    return nullptr;
  });
  add("GET", "/api/model", Body::kNone, "the model image (application/octet-stream)",
      [sp](const Request&, Response& res) -> json {
        const std::vector<std::uint8_t> image = sp->Image();
        res.status = 200;
        res.set_header("Cache-Control", "no-store");
        res.set_header("Content-Disposition", "attachment; filename=\"beckon-model.bkmi\"");
        res.set_content(reinterpret_cast<const char*>(image.data()), image.size(), "application/octet-stream");
        return nullptr;
      });
  add("POST", "/api/gesture", Body::kJson, "perform a gesture: {\"gesture\": \"come_closer\" | \"go_away\" | \"stop\"}",
      [sp](const Request& req, Response& res) -> json {
        const json body = ParseJsonBody(req, false);
        if (!body.contains("gesture")) throw TeachError(400, "bad-request", "missing \"gesture\": " + KeysInWords(sp->vocabulary()));
        const std::optional<Gesture> g = GestureFromJson(body["gesture"], sp->vocabulary());
        if (!g) {
          // Not the whole value: an answer never echoes kilobytes of what a client sent.
          throw TeachError(400, "unknown-gesture",
                           "unknown gesture " + Shown(body["gesture"].dump()) + ": use " + KeysInWords(sp->vocabulary()));
        }
        return SendAnswer(res, sp->Perform(*g));
      });
  add("POST", "/api/upload", Body::kBinary,
      "perform a recorded stream: the file's bytes; ?name=FILE.csv&window=N",
      [sp](const Request& req, Response& res) -> json {
        std::size_t window = 0;
        if (req.has_param("window")) {
          const std::string w = req.get_param_value("window");
          if (w.empty() || w.size() > 6 || w.find_first_not_of("0123456789") != std::string::npos) {
            throw TeachError(400, "bad-window-index", "window must be a whole number (0 = the first usable window)");
          }
          window = static_cast<std::size_t>(std::stoul(w));
        }
        return SendAnswer(res, sp->PerformRecording(req.body, req.get_param_value("name"), window));
      });
  add("POST", "/api/reward", Body::kJson, "reward the pending decision: {\"reward\": 1 | -1 | 0}",
      [sp](const Request& req, Response& res) -> json {
        const json body = ParseJsonBody(req, false);
        if (!body.contains("reward")) throw TeachError(400, "bad-request", "missing \"reward\": 1 (good), -1 (bad) or 0 (done)");
        const json& v = body["reward"];
        int r = 2;
        if (v.is_number_integer()) {
          const auto i = v.get<long long>();
          if (i >= -1 && i <= 1) r = static_cast<int>(i);
        } else if (v.is_string()) {
          const std::string t = v.get<std::string>();
          r = t == "good" ? 1 : t == "bad" ? -1 : t == "done" ? 0 : 2;
        }
        if (r == 2) throw TeachError(400, "bad-reward", "reward " + Shown(v.dump()) + " is not 1 (good), -1 (bad) or 0 (done)");
        return SendAnswer(res, sp->Reward(r));
      });
  add("POST", "/api/undo", Body::kOptionalJson, "take back the last reward (a done too): the engine as it was before it",
      [sp](const Request& req, Response& res) -> json {
        (void)ParseJsonBody(req, true);  // "{" is refused like everywhere else, and nothing is undone
        return SendAnswer(res, sp->Undo());
      });
  add("POST", "/api/auto", Body::kJson, "the automatic goal teacher: {\"on\": true, \"rate_hz\": 4} (done within state world.tolerance)",
      [sp](const Request& req, Response& res) -> json {
        const json body = ParseJsonBody(req, false);
        if (!body.contains("on") || !body["on"].is_boolean()) throw TeachError(400, "bad-request", "\"on\" must be true or false");
        std::optional<double> rate;
        if (body.contains("rate_hz")) {
          if (!body["rate_hz"].is_number()) throw TeachError(400, "bad-rate", "\"rate_hz\" must be a number in [0.2, 20]");
          rate = body["rate_hz"].get<double>();
        }
        std::optional<double> tolerance;
        if (body.contains("tolerance")) {
          if (!body["tolerance"].is_number()) throw TeachError(400, "bad-tolerance", "\"tolerance\" must be a number: the learner's (state world.tolerance)");
          tolerance = body["tolerance"].get<double>();
        }
        return SendAnswer(res, sp->SetAuto(body["on"].get<bool>(), rate, tolerance));
      });
  add("POST", "/api/save", Body::kOptionalJson, "save the model to the --model file",
      [sp](const Request& req, Response& res) -> json {
        (void)ParseJsonBody(req, true);
        return SendAnswer(res, sp->Save());
      });
  add("POST", "/api/load", Body::kBinaryOrJson, "load the model: from the --model file, or the image in the body",
      [sp](const Request& req, Response& res) -> json {
        if (MediaType(req) == "application/octet-stream") {
          if (req.body.empty()) throw TeachError(400, "empty-body", "send the bytes of a model image, or a JSON body to load the --model file");
          const std::vector<std::uint8_t> image(req.body.begin(), req.body.end());
          return SendAnswer(res, sp->LoadImage(image, "an uploaded image"));
        }
        (void)ParseJsonBody(req, true);
        return SendAnswer(res, sp->Load());
      });
  add("POST", "/api/reset", Body::kOptionalJson, "start over: a fresh, pretrained engine",
      [sp](const Request& req, Response& res) -> json {
        (void)ParseJsonBody(req, true);
        return SendAnswer(res, sp->Reset());
      });

  for (const Route& r : routes) {
    if (r.path.rfind("/api", 0) == 0) {
      impl_->route_list.push_back({{"method", r.method}, {"path", r.path}, {"summary", r.summary}});
    }
  }
  impl_->Register(routes);

  svr.set_error_handler(httplib::Server::HandlerWithResponse([](const Request&, Response& res) {
    // An answer with its own body is kept; "Handled" makes httplib frame it (Content-Length) on
    // every path, the Expect: 100-continue refusal included (it sent no length there).
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Handled;
    switch (res.status) {
      case 404:
        // The path is not echoed: an answer never reflects what a foreign page put in a URL.
        SendError(res, 404, "not-found", "no such route (GET /api lists them)");
        break;
      case 413:
        SendError(res, 413, "payload-too-large", "the request body exceeds the 8 MiB limit");
        break;
      case 400:
        SendError(res, 400, "bad-request", "the request could not be parsed");
        break;
      case 414:
        SendError(res, 414, "uri-too-long", "the request line exceeds 8 KiB");
        break;
      default:
        SendError(res, res.status, "error", "the request failed");
        break;
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  svr.set_exception_handler([](const Request&, Response& res, std::exception_ptr ep) {
    std::string what = "unexpected error";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    SendError(res, 500, "internal", what);
  });
}

TeachServer::~TeachServer() { Stop(); }

int TeachServer::Bind(const std::string& host, int port) {
  if (port < 0 || port > 65535) throw std::runtime_error("port " + std::to_string(port) + " is not in 0..65535");
  impl_->host = host;
  int bound = port;
  if (port == 0) {
    bound = impl_->server.bind_to_any_port(host);
  } else if (!impl_->server.bind_to_port(host, port)) {
    bound = -1;
  }
  if (bound <= 0) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             (port == 0 ? "" : " (in use? try --port 0 for any free port)"));
  }
  impl_->server.WidenBacklog();
  // Decided from the socket, not the spelling (issue 24): 127.1, 2130706433, 0:0:0:0:0:0:0:1,
  // "" and a name from /etc/hosts all bind loopback, and all keep the rebinding guard.
  impl_->address = impl_->server.BoundAddress();
  impl_->loopback = impl_->server.BoundToLoopback();
  impl_->port = bound;
  impl_->ListAllowedHosts();
  impl_->bound = true;
  return bound;
}

void TeachServer::AllowHost(const std::string& name) {
  impl_->extra_names.push_back(name);
  if (impl_->bound) impl_->ListAllowedHosts();
}

std::string TeachServer::address() const { return impl_->address; }

std::string TeachServer::ExposureWarning() const {
  if (impl_->loopback) return "";
  return "listening on " + impl_->host +
         ", not a loopback address: anyone who can reach this machine on port " + std::to_string(impl_->port) +
         " can drive the robot, reset it, download the model and overwrite the --model file; no password "
         "protects it";
}

void TeachServer::Start() {
  if (!impl_->bound) throw std::logic_error("TeachServer::Start before Bind");
  impl_->finished = false;
  impl_->thread = std::thread([impl = impl_.get()] {
    impl->server.listen_after_bind();
    impl->finished = true;
  });
}

void TeachServer::Stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  // httplib's stop() is a no-op until the listening loop runs: wait for it to start (or end).
  // Wake every connection first: idle and half-sent requests end now, running handlers finish.
  impl_->server.BeginStop();
  bool stopped = false;
  while (!impl_->finished) {
    if (!stopped && impl_->server.is_running()) {
      impl_->server.stop();
      stopped = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  impl_->thread.join();
}

bool TeachServer::running() const { return impl_->server.is_running(); }

}  // namespace beckon::host
