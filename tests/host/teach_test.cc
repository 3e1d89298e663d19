// beckon teach (issue 6): the session and its HTTP API, in process, through httplib's client.
// Every error path answers 4xx with a JSON message, and the server keeps serving afterwards.
#include "teach/teach.h"

#include <doctest/doctest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include "datasets/dataset.h"
#include "ideal_teach_data.h"
#include "temp_dir.h"

// After every Eigen header: glibc's <resolv.h> (included by httplib.h) defines a macro `_res`.
#include <httplib.h>

namespace bh = beckon::host;
using nlohmann::json;

namespace {

using beckon::test::IdealTeachData;

bh::TeachConfig QuickConfig(const std::string& model_path = "") {
  bh::TeachConfig c;
  c.seed = 1;
  c.pretrain_epochs = 5;  // enough nodes for distinct gestures; the tests are about the API
  c.model_path = model_path;
  return c;
}

/// A session and its server on a free loopback port, with a client.
struct Served {
  explicit Served(const bh::TeachConfig& config = QuickConfig())
      : session(std::make_unique<bh::TeachSession>(IdealTeachData(), config)), server(*session) {
    port = server.Bind("127.0.0.1", 0);
    server.Start();
    client = std::make_unique<httplib::Client>("127.0.0.1", port);
    client->set_read_timeout(30, 0);
  }
  ~Served() { server.Stop(); }

  httplib::Result Post(const std::string& path, const std::string& body, const char* type = "application/json") {
    return client->Post(path.c_str(), body, type);
  }
  httplib::Result Get(const std::string& path) { return client->Get(path.c_str()); }

  std::unique_ptr<bh::TeachSession> session;
  bh::TeachServer server;
  int port = 0;
  std::unique_ptr<httplib::Client> client;
};

json Body(const httplib::Result& r) {
  REQUIRE(r);
  const json j = json::parse(r->body, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  return j;
}

/// The request failed with `status` and error `code`, said why, and the server still answers.
void ExpectError(Served& s, const httplib::Result& r, int status, const std::string& code) {
  REQUIRE(r);
  CHECK(r->status == status);
  CHECK(r->get_header_value("Content-Type").find("application/json") == 0);
  const json j = Body(r);
  CHECK(j["error"] == code);
  CHECK(j["status"] == status);
  CHECK_FALSE(j["message"].get<std::string>().empty());
  const auto alive = s.Get("/api/state");
  REQUIRE(alive);
  CHECK(alive->status == 200);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("teach: the data has one recorded window per gesture for the ideal dataset") {
  const bh::TeachData& d = IdealTeachData();
  CHECK(d.dataset.samples.size() == 750);
  REQUIRE(d.windows.size() == 3);
  for (const bh::GestureWindow& w : d.windows) CHECK(w.frames.size() == beckon::kWindowFrames);
}

TEST_CASE("teach API: the page, its assets and the route list are served") {
  Served s;
  auto page = s.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type").find("text/html") == 0);
  CHECK(page->body.find("teach.js") != std::string::npos);
  CHECK(page->get_header_value("Content-Security-Policy").find("default-src 'self'") != std::string::npos);
  for (const char* asset : {"/index.html", "/teach.js", "/teach.css"}) {
    auto r = s.Get(asset);
    REQUIRE(r);
    CHECK(r->status == 200);
    CHECK_FALSE(r->body.empty());
  }
  const json routes = Body(s.Get("/api"));
  // The route list is the API's contract (docs/teach.md): exactly these, each with a summary,
  // and every GET among them is served.
  const std::set<std::string> api = {"GET /api",         "GET /api/constants", "GET /api/state",  "GET /api/model",  "POST /api/gesture",
                                     "POST /api/upload", "POST /api/reward", "POST /api/undo",  "POST /api/auto",
                                     "POST /api/save",   "POST /api/load",  "POST /api/reset"};
  std::set<std::string> listed;
  for (const json& r : routes["routes"]) {
    const std::string method = r["method"].get<std::string>();
    const std::string path = r["path"].get<std::string>();
    listed.insert(method + " " + path);
    CHECK_FALSE(r["summary"].get<std::string>().empty());
    if (method == "GET") {
      const auto answer = s.Get(path);
      REQUIRE(answer);
      CHECK(answer->status == 200);
    }
  }
  CHECK(listed == api);
  CHECK(routes["routes"].size() == api.size());  // no route listed twice
  const json state = Body(s.Get("/api/state"));
  CHECK(state["session"]["dataset"] == "ideal");
  CHECK(state["gng"]["nodes"].size() >= 3);
  CHECK(state["pending"] == false);
  CHECK(state["last"].is_null());
  CHECK(state["robot"]["pose"]["x"].get<double>() == doctest::Approx(bh::kSpawnX).epsilon(1e-4));
  CHECK(state["world"]["background"] == json::array({69, 86, 255}));
  CHECK(state["world"]["pen"] == json::array({179, 184, 255}));
}

TEST_CASE("teach API: every error path is a 4xx with a JSON message, and the server keeps serving") {
  Served s;
  SUBCASE("malformed JSON") {
    ExpectError(s, s.Post("/api/gesture", "{\"gesture\": "), 400, "bad-json");
    ExpectError(s, s.Post("/api/reward", "not json at all"), 400, "bad-json");
    ExpectError(s, s.Post("/api/gesture", "[\"come_closer\"]"), 400, "bad-json");
    ExpectError(s, s.Post("/api/gesture", ""), 400, "bad-json");
    ExpectError(s, s.Post("/api/auto", "{\"on\": tru}"), 400, "bad-json");
  }
  SUBCASE("oversized bodies") {
    ExpectError(s, s.Post("/api/upload", std::string(bh::TeachServer::kMaxBodyBytes + 1024, 'x'), "application/octet-stream"),
                413, "payload-too-large");
    ExpectError(s, s.Post("/api/reward", "{\"pad\": \"" + std::string(bh::TeachServer::kMaxJsonBytes, ' ') + "\"}"), 413,
                "payload-too-large");
  }
  SUBCASE("wrong methods") {
    auto r = s.Get("/api/reward");
    ExpectError(s, r, 405, "method-not-allowed");
    CHECK(r->get_header_value("Allow") == "POST");
    ExpectError(s, s.Post("/api/state", "{}"), 405, "method-not-allowed");
    ExpectError(s, s.client->Delete("/api/gesture"), 405, "method-not-allowed");
    ExpectError(s, s.client->Put("/", "x", "text/plain"), 405, "method-not-allowed");
  }
  SUBCASE("unknown routes") {
    ExpectError(s, s.Get("/api/nothing"), 404, "not-found");
    ExpectError(s, s.Get("/favicon.ico"), 404, "not-found");
    ExpectError(s, s.Post("/api/gestures", "{}"), 404, "not-found");
  }
  SUBCASE("reward before a gesture") {
    ExpectError(s, s.Post("/api/reward", R"({"reward": 1})"), 409, "no-pending-decision");
  }
  SUBCASE("bad reward values") {
    REQUIRE(s.Post("/api/gesture", R"({"gesture": "stop"})")->status == 200);
    ExpectError(s, s.Post("/api/reward", R"({"reward": 2})"), 400, "bad-reward");
    ExpectError(s, s.Post("/api/reward", R"({"reward": -2})"), 400, "bad-reward");
    ExpectError(s, s.Post("/api/reward", R"({"reward": 0.5})"), 400, "bad-reward");
    ExpectError(s, s.Post("/api/reward", R"({"reward": "great"})"), 400, "bad-reward");
    ExpectError(s, s.Post("/api/reward", R"({"reward": null})"), 400, "bad-reward");
    ExpectError(s, s.Post("/api/reward", R"({"rewards": 1})"), 400, "bad-request");
    // None of them consumed the pending decision.
    CHECK(Body(s.Get("/api/state"))["pending"] == true);
    CHECK(s.Post("/api/reward", R"({"reward": "good"})")->status == 200);
    ExpectError(s, s.Post("/api/reward", R"({"reward": 1})"), 409, "no-pending-decision");
  }
  SUBCASE("unknown gestures") {
    ExpectError(s, s.Post("/api/gesture", R"({"gesture": "wave"})"), 400, "unknown-gesture");
    ExpectError(s, s.Post("/api/gesture", R"({"gesture": 1})"), 400, "unknown-gesture");
    ExpectError(s, s.Post("/api/gesture", R"({"move": "stop"})"), 400, "bad-request");
    CHECK(Body(s.Get("/api/state"))["last"].is_null());
  }
  SUBCASE("wrong media types and foreign hosts") {
    ExpectError(s, s.Post("/api/gesture", R"({"gesture": "stop"})", "text/plain"), 415, "unsupported-media-type");
    ExpectError(s, s.Post("/api/reset", "", "application/x-www-form-urlencoded"), 415, "unsupported-media-type");
    ExpectError(s, s.Post("/api/upload", "timestamp_us\n", "text/csv"), 415, "unsupported-media-type");
    auto r = s.client->Get("/api/state", httplib::Headers{{"Host", "attacker.example:80"}});
    ExpectError(s, r, 403, "forbidden-host");
  }
  SUBCASE("uploads that are not recordings") {
    ExpectError(s, s.Post("/api/upload", "", "application/octet-stream"), 400, "empty-body");
    ExpectError(s, s.Post("/api/upload", "hello, world\n\x01\x02\x03", "application/octet-stream"), 422, "unreadable-recording");
    ExpectError(s, s.Post("/api/upload?window=x", "a", "application/octet-stream"), 400, "bad-window-index");
  }
  SUBCASE("model images and files") {
    ExpectError(s, s.Post("/api/save", "{}"), 409, "no-model-file");
    ExpectError(s, s.Post("/api/load", "{}"), 409, "no-model-file");
    const std::uint64_t before = Body(s.Get("/api/state"))["revision"];
    ExpectError(s, s.Post("/api/load", "not an image", "application/octet-stream"), 422, "bad-image");
    auto image = s.Get("/api/model");
    REQUIRE(image);
    REQUIRE(image->status == 200);
    std::string corrupt = image->body;
    corrupt[corrupt.size() / 2] = static_cast<char>(corrupt[corrupt.size() / 2] ^ 0x40);
    ExpectError(s, s.Post("/api/load", corrupt, "application/octet-stream"), 422, "bad-image");
    CHECK(Body(s.Get("/api/state"))["revision"] == before);  // nothing changed
  }
  SUBCASE("automatic teacher settings") {
    ExpectError(s, s.Post("/api/auto", R"({"on": "yes"})"), 400, "bad-request");
    ExpectError(s, s.Post("/api/auto", R"({"on": true, "rate_hz": 1000})"), 400, "bad-rate");
    ExpectError(s, s.Post("/api/auto", R"({"on": true, "tolerance": -1})"), 400, "bad-tolerance");
    CHECK(Body(s.Get("/api/state"))["auto"]["on"] == false);
  }
  // After all of that the session works normally.
  const json perf = Body(s.Post("/api/gesture", R"({"gesture": "go_away"})"));
  CHECK(perf["performance"]["gesture"] == "go_away");
}

TEST_CASE("teach API: perform, reward, and the next performance shows what was learned") {
  Served s;
  const json first = Body(s.Post("/api/gesture", R"({"gesture": "come_closer"})"));
  const json& p1 = first["performance"];
  CHECK(p1["decision"]["branch"] == "extend");
  CHECK(p1["robot"]["status"] == "reached");
  const json& end = p1["robot"]["end"];
  CHECK(std::hypot(end["x"].get<double>() - bh::kSpawnX, end["y"].get<double>() - bh::kSpawnY) > 0.05);
  CHECK(first["state"]["pending"] == true);
  CHECK(first["state"]["robot"]["pose"] == end);
  CHECK(p1["neighbourhood"][0] == p1["decision"]["node"]);
  CHECK(p1["robot"]["path"].size() >= 2);

  const json r1 = Body(s.Post("/api/reward", R"({"reward": 1})"));
  CHECK(r1["reward"]["reward"] == 1);
  CHECK(r1["state"]["pending"] == false);
  CHECK(r1["state"]["history"].size() == 1);
  const json& row = r1["state"]["gestures"][0];
  CHECK(row["key"] == "come_closer");
  CHECK(row["good"] == 1);
  CHECK(row["performed"] == 1);

  // Good: the same gesture extends the rewarded action one step further.
  const json second = Body(s.Post("/api/gesture", R"({"gesture": "come_closer"})"));
  const double q1 = p1["decision"]["q"];
  const double q2 = second["performance"]["decision"]["q"];
  CHECK(q2 == doctest::Approx(q1 + 0.1).epsilon(1e-3));

  // Done: the node is trained, and performing the gesture again repeats its action.
  const json done = Body(s.Post("/api/reward", R"({"reward": 0})"));
  CHECK(done["reward"]["trained"] == true);
  CHECK(done["state"]["reference"]["trained"] == true);
  CHECK(done["state"]["gestures"][0]["trained"] == true);
  CHECK(done["state"]["gng"]["trained"] >= 1);
  const json third = Body(s.Post("/api/gesture", R"({"gesture": "come_closer"})"));
  CHECK(third["performance"]["decision"]["branch"] == "trained");
  CHECK(third["performance"]["decision"]["action"] == second["performance"]["decision"]["action"]);

  // The state is the server's: a new client (a reloaded page) sees the same.
  httplib::Client other("127.0.0.1", s.port);
  const auto again = other.Get("/api/state");
  REQUIRE(again);
  const json state = json::parse(again->body);
  CHECK(state["history"].size() == 2);
  CHECK(state["gestures"][0]["trained"] == true);
  CHECK(state["rewards"]["good"] == 1);
  CHECK(state["rewards"]["done"] == 1);
}

TEST_CASE("teach API: uploading a recorded stream performs its window") {
  Served s;
  const std::string take = ReadFile(bh::BundledLabanDir() + "/Ges05_demopoint.csv");
  REQUIRE_FALSE(take.empty());
  const json out = Body(s.Post("/api/upload?name=Ges05_demopoint.csv", take, "application/octet-stream"));
  CHECK(out["performance"]["gesture"] == "stop");  // the take's name says which gesture it is
  CHECK(out["performance"]["by"] == "upload");
  CHECK(out["usable_windows"] == 1);
  CHECK(out["state"]["pending"] == true);
  CHECK(out["performance"]["origin"].get<std::string>().find("Ges05_demopoint.csv") == 0);
  // The same take performed by its button reaches the same node.
  CHECK(s.Post("/api/reward", R"({"reward": -1})")->status == 200);
  const json button = Body(s.Post("/api/gesture", R"({"gesture": "stop"})"));
  CHECK(button["performance"]["decision"]["node"] == out["performance"]["decision"]["node"]);
  // Without a name that maps to a gesture, it is an unlabelled performance, still rewardable.
  const json anon = Body(s.Post("/api/upload", take, "application/octet-stream"));
  CHECK(anon["performance"]["gesture"].is_null());
  CHECK(s.Post("/api/reward", R"({"reward": 1})")->status == 200);
  ExpectError(s, s.Post("/api/upload?window=3", take, "application/octet-stream"), 400, "bad-window-index");
}

TEST_CASE("teach API: the automatic teacher performs and rewards by itself") {
  Served s;
  const json on = Body(s.Post("/api/auto", R"({"on": true, "rate_hz": 20})"));
  CHECK(on["auto"]["on"] == true);
  ExpectError(s, s.Post("/api/gesture", R"({"gesture": "stop"})"), 409, "auto-on");
  json state;
  for (int i = 0; i < 200; ++i) {
    state = Body(s.Get("/api/state"));
    if (state["auto"]["episodes"].get<int>() >= 6) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CHECK(state["auto"]["episodes"].get<int>() >= 6);
  CHECK(state["history"].back()["by"] == "auto");
  const json off = Body(s.Post("/api/auto", R"({"on": false})"));
  CHECK(off["state"]["auto"]["on"] == false);
  for (int g = 0; g < 3; ++g) CHECK(off["state"]["gestures"][g]["performed"].get<int>() >= 2);
}

TEST_CASE("teach: save, load and the model file at start") {
  const beckon::test::TempDir dir;
  const std::string path = dir.Path("model.bkmi");
  {
    Served s(QuickConfig(path));
    REQUIRE(s.Post("/api/gesture", R"({"gesture": "go_away"})")->status == 200);
    REQUIRE(s.Post("/api/reward", R"({"reward": 0})")->status == 200);
    ExpectError(s, s.Post("/api/load", "{}"), 409, "no-saved-model");
    const json saved = Body(s.Post("/api/save", ""));
    CHECK(saved["saved"] == path);
    CHECK(std::filesystem::file_size(path) == saved["bytes"].get<std::size_t>());
    // Forget it (start over), then load it back.
    CHECK(Body(s.Post("/api/reset", "{}"))["state"]["gestures"][1]["trained"] == false);
    const json loaded = Body(s.Post("/api/load", "{}"));
    CHECK(loaded["loaded"] == path);
    CHECK(loaded["state"]["gestures"][1]["trained"] == true);
    // The downloaded image is the saved one and loads as a body too.
    const auto image = s.Get("/api/model");
    REQUIRE(image);
    CHECK(image->body == ReadFile(path));
    CHECK(Body(s.Post("/api/load", image->body, "application/octet-stream"))["state"]["gestures"][1]["trained"] == true);
  }
  {
    // A new session with that file starts from it (no pretraining).
    bh::TeachSession again(IdealTeachData(), QuickConfig(path));
    CHECK(again.start_note().find("loaded the model") == 0);
    CHECK(again.State()["gestures"][1]["trained"] == true);
  }
  {
    // A damaged file stops the start with one message, nothing half-loaded.
    std::string bytes = ReadFile(path);
    bytes[200] = static_cast<char>(bytes[200] ^ 0x01);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    std::string what;
    try {
      bh::TeachSession broken(IdealTeachData(), QuickConfig(path));
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    CHECK(what == path + ": cannot load the model: not a usable model image: bad-checksum");
  }
}

TEST_CASE("teach: the terminal view shows the pose and the status") {
  bh::TeachSession s(IdealTeachData(), QuickConfig());
  std::string text = bh::RenderTty(s.State(), 140, "hello");
  CHECK(text.find("turtle   x   5.544   y   5.544   theta    0.0 deg") != std::string::npos);
  CHECK(text.find("> hello") != std::string::npos);
  CHECK(text.find("+--------") == 0);  // the map, at 140 columns
  (void)s.Perform(beckon::Gesture::kGoAway);
  (void)s.Reward(1);
  text = bh::RenderTty(s.State(), 80, "");
  CHECK(text.find("turtle   x   5.6") != std::string::npos);  // 0.1 ahead, within the controller's 0.01
  CHECK(text.find("( 0.10,  0.00)    0.100      1    0    0  no") != std::string::npos);
  CHECK(text.find("rewards  good 1  bad 0  done 0") != std::string::npos);
  CHECK(text.find("+--------") == std::string::npos);  // no map below 100 columns
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find('\n', start);
    CHECK(end - start <= 80);
    start = end + 1;
  }
}

TEST_CASE("teach: the terminal view fits any width, cuts nothing, and says who pressed") {
  bh::TeachSession s(IdealTeachData(), QuickConfig());
  (void)s.Perform(beckon::Gesture::kStop);
  const json state = s.State();
  // Every word the view writes at a width wide enough for every line, in order...
  auto words = [](const std::string& text) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < text.size()) {
      const std::size_t start = text.find_first_not_of(" \n|+-", i);
      if (start == std::string::npos) break;
      const std::size_t end = text.find_first_of(" \n", start);
      out.push_back(text.substr(start, end - start));
      i = end == std::string::npos ? text.size() : end;
    }
    return out;
  };
  const std::string wide = bh::RenderTty(state, 99, "a message long enough to need folding on a narrow terminal, more than sixty columns");
  CHECK(wide.find("(you)") != std::string::npos);  // a person's own press
  CHECK(wide.find("(teacher)") == std::string::npos);
  CHECK(wide.find("u undo") != std::string::npos);
  CHECK(wide.find("s save - q quit") != std::string::npos);
  const std::vector<std::string> all = words(wide);
  for (int width : {24, 40, 60, 80, 99, 100, 120, 127, 128, 150, 200}) {
    CAPTURE(width);
    const std::string text =
        bh::RenderTty(state, width, "a message long enough to need folding on a narrow terminal, more than sixty columns");
    std::size_t longest = 0;
    for (std::size_t start = 0; start < text.size();) {
      const std::size_t end = text.find('\n', start);
      longest = std::max(longest, end - start);
      start = end + 1;
    }
    CHECK(longest <= static_cast<std::size_t>(width));
    // ... is still there at every width (words longer than the width come in pieces).
    if (width >= 40 && width < 128) CHECK(words(text) == all);  // no map below 128 columns
    CHECK((text.find("+--------") == 0) == (width >= 128));
    CHECK(text.find("quit") != std::string::npos);
    CHECK(text.find("trained") != std::string::npos);
  }
}

TEST_CASE("teach: undo takes back a reward, a done too, and leaves the engine byte for byte as before") {
  bh::TeachConfig config = QuickConfig();
  config.engine.learner.rule = beckon::UpdateRule::kMonotone;
  config.engine.learner.retrain_on_miss = true;
  bh::TeachSession s(IdealTeachData(), config);
  CHECK_THROWS_AS(s.Undo(), bh::TeachError);  // nothing to take back yet
  json out = s.Perform(beckon::Gesture::kComeCloser).Json();
  const std::vector<unsigned char> before = s.EngineBytes();
  const json state_before = out["state"];
  CHECK_FALSE(state_before["last"].contains("reward"));
  CHECK(state_before["last"] == out["performance"]);
  CHECK(s.Reward(1).Json()["state"]["last"]["reward"] == 1);
  CHECK(s.EngineBytes() != before);
  out = s.Undo().Json();
  CHECK(s.EngineBytes() == before);
  CHECK(out["state"]["pending"] == true);
  CHECK(out["state"]["last"] == state_before["last"]);  // the reward is gone from the performance too
  CHECK(out["undone"]["reward"] == 1);
  CHECK(out["state"]["history"] == state_before["history"]);
  CHECK(out["state"]["rewards"] == state_before["rewards"]);
  // Rewarded again, differently: the engine follows the new reward.
  (void)s.Reward(0);
  CHECK(s.State()["reference"]["trained"] == true);
  // The done taken back: trained no more, and the same decision waits for a reward.
  const json done_state = s.Undo().Json()["state"];
  CHECK(s.EngineBytes() == before);
  CHECK(done_state["reference"]["trained"] == false);
  CHECK(done_state["last"]["decision"] == state_before["last"]["decision"]);
  // Several in a row, back to the first.
  (void)s.Reward(1);
  const json second = s.Perform(beckon::Gesture::kComeCloser).Json()["performance"];
  (void)s.Reward(-1);
  CHECK(s.Undo().Json()["state"]["last"] == second);
  // Past a later performance: the page shows the first one again, waiting for its reward.
  CHECK(s.Undo().Json()["state"]["last"] == state_before["last"]);
  CHECK(s.EngineBytes() == before);
  CHECK_THROWS_AS(s.Undo(), bh::TeachError);
}

TEST_CASE("teach: undo past the history limit brings back the entry the reward pushed out") {
  bh::TeachConfig config = QuickConfig();
  config.history_limit = 3;
  bh::TeachSession s(IdealTeachData(), config);
  for (int i = 0; i < 4; ++i) {
    (void)s.Perform(beckon::Gesture::kGoAway);
    (void)s.Reward(1);
  }
  auto seq_list = [](const json& state) {
    std::vector<int> out;
    for (const json& e : state["history"]) out.push_back(e["seq"].get<int>());
    return out;
  };
  CHECK(seq_list(s.State()) == std::vector<int>{2, 3, 4});
  (void)s.Undo();
  CHECK(seq_list(s.State()) == std::vector<int>{1, 2, 3});
  (void)s.Undo();
  CHECK(seq_list(s.State()) == std::vector<int>{1, 2});
}

TEST_CASE("teach: the state's GNG picture follows the model, and an answer's state is what GET serves") {
  Served served;
  bh::TeachSession& s = *served.session;
  const json before = s.State();
  const json performed = s.Perform(beckon::Gesture::kComeCloser).Json();
  // A decision changes the state but not the model: the picture stays, the revision moves.
  CHECK(performed["state"]["gng"] == before["gng"]);
  CHECK(performed["state"]["revision"].get<std::uint64_t>() > before["revision"].get<std::uint64_t>());
  CHECK(performed["state"]["last"]["seq"] == 1);
  CHECK(Body(served.Get("/api/state")) == performed["state"]);

  const int node = performed["performance"]["decision"]["node"].get<int>();
  const json rewarded = s.Reward(1).Json();
  const json& gng = rewarded["state"]["gng"];
  // The reward's GNG step is one more input, and the rewarded node shows its reward.
  CHECK(gng["inputs"].get<int>() == before["gng"]["inputs"].get<int>() + 1);
  bool found = false;
  std::set<int> ids;
  for (const json& n : gng["nodes"]) {
    ids.insert(n["id"].get<int>());
    if (n["id"] == node) {
      found = true;
      CHECK(n["reward"] == "good");
      CHECK(n["action"] == performed["performance"]["decision"]["action"]);
    }
  }
  CHECK(found);
  CHECK(ids.size() == gng["nodes"].size());
  std::set<std::pair<int, int>> edges;
  for (const json& e : gng["edges"]) {
    const int a = e[0].get<int>();
    const int b = e[1].get<int>();
    CHECK(a < b);
    CHECK(ids.count(a) == 1);
    CHECK(ids.count(b) == 1);
    CHECK(edges.insert({a, b}).second);  // each edge once
  }
  CHECK(Body(served.Get("/api/state")) == rewarded["state"]);
  // Undo restores the model byte for byte: the picture is the one before the reward again.
  const json undone = s.Undo().Json();
  CHECK(undone["state"]["gng"] == performed["state"]["gng"]);
}

TEST_CASE("teach: after done the buttons say what they will do, and the state shows stored against reached") {
  bh::TeachConfig config = QuickConfig();
  config.engine.learner.rule = beckon::UpdateRule::kMonotone;
  config.engine.learner.retrain_on_miss = true;
  config.preset = "few-rewards";
  bh::TeachSession s(IdealTeachData(), config);
  json st = s.Perform(beckon::Gesture::kStop).Json()["state"];
  CHECK(st["session"]["rule"] == "monotone");
  CHECK(st["session"]["preset"] == "few-rewards");
  CHECK(st["buttons"]["bad"].get<std::string>().find("another direction") != std::string::npos);
  (void)s.Reward(0);
  st = s.Perform(beckon::Gesture::kStop).Json()["state"];
  CHECK(st["last"]["decision"]["branch"] == "trained");
  CHECK(st["buttons"]["good"].get<std::string>().find("nothing changes") != std::string::npos);
  CHECK(st["buttons"]["bad"].get<std::string>().find("learns again") != std::string::npos);
  // The action is stored where the turtle ended: no wall in the way of 0.1 units.
  CHECK(st["reference"]["stored_differs"] == false);
  CHECK(std::fabs(st["reference"]["stored"]["x"].get<double>() - st["reference"]["reached"]["x"].get<double>()) < 0.05);
}

TEST_CASE("teach: the paper's rule stores an action beyond the wall, and the state says so") {
  bh::TeachConfig config = QuickConfig();
  config.engine.learner.step_len = 4.0F;  // two good steps leave the world
  config.engine.learner.step_max = 10.0F;
  bh::TeachSession s(IdealTeachData(), config);
  for (int i = 0; i < 2; ++i) {
    (void)s.Perform(beckon::Gesture::kComeCloser);
    (void)s.Reward(1);
  }
  const json st = s.Perform(beckon::Gesture::kComeCloser).Json()["state"];
  (void)s.Reward(1);
  const json after = s.State();
  CHECK(after["reference"]["stored"]["x"].get<double>() > beckon::kTurtlesimHalfExtent);
  CHECK(after["reference"]["stored_differs"] == true);
  CHECK(after["reference"]["stored_note"].get<std::string>().find("wall") != std::string::npos);
  CHECK((st["last"]["robot"]["hit_wall"] == true || st["last"]["robot"]["goal_clamped"] == true));
}

TEST_CASE("teach: no stored/reached warning before the reward, and the note's reason is the true one") {
  bh::TeachConfig config = QuickConfig();
  config.engine.learner = beckon::FewRewardsLearner();
  bh::TeachSession s(IdealTeachData(), config);
  const json st = s.Perform(beckon::Gesture::kComeCloser).Json()["state"];
  // The fresh node stores the start pose, the robot ended a step away: only the unrewarded trial.
  const double gap = std::hypot(st["reference"]["stored"]["x"].get<double>() - st["reference"]["reached"]["x"].get<double>(),
                                st["reference"]["stored"]["y"].get<double>() - st["reference"]["reached"]["y"].get<double>());
  REQUIRE(gap > 0.05);
  CHECK(st["reference"]["stored_differs"] == false);
  CHECK(st["reference"]["stored_note"] == "");
  // "Bad" keeps the start pose: the note says the node has no good action, not that it kept one.
  const json after = s.Reward(-1).Json()["state"];
  CHECK(after["reference"]["stored_differs"] == true);
  const std::string note = after["reference"]["stored_note"].get<std::string>();
  CAPTURE(note);
  CHECK(note.find("no good action yet") != std::string::npos);
  CHECK(note.find("kept its last good action") == std::string::npos);
  CHECK(note.find("wall") == std::string::npos);
}

namespace {

// The bundled takes as four gestures: the paper's three and "balance" (Ges02_balancinghands).
const bh::TeachData& FourGestureData() {
  static const bh::TeachData data = [] {
    bh::DatasetOptions o;
    o.gestures = bh::GestureMap::FromVocabularyJson(
        R"({"gestures": [
          {"key": "come_closer", "title": "come closer", "labels": ["Ges04_comehere"], "goal": {"x": 3.95, "y": 3.95, "theta_deg": 45}},
          {"key": "go_away", "title": "go away", "labels": ["Ges01_wavehand"], "goal": {"x": 3.95, "y": -3.95, "theta_deg": 315}},
          {"key": "stop", "title": "stop", "labels": ["Ges05_demopoint"], "goal": {"x": -3.95, "y": -3.95, "theta_deg": 225}},
          {"key": "balance", "title": "balancing hands", "labels": ["Ges02_balancinghands"], "goal": {"x": 0, "y": 4.5, "theta_deg": 90}}]})",
        "four.json");
    // The bundled takes and a copy of one under the fourth gesture's name.
    static const beckon::test::TempDir dir;
    std::filesystem::create_directories(dir.Path("takes"));
    for (const char* t : {"Ges01_wavehand", "Ges04_comehere", "Ges05_demopoint"}) {
      std::filesystem::copy_file(bh::BundledLabanDir() + "/" + t + ".csv", dir.Path(std::string("takes/") + t + ".csv"));
    }
    std::filesystem::copy_file(bh::BundledLabanDir() + "/Ges01_wavehand.csv", dir.Path("takes/Ges02_balancinghands.csv"));
    return bh::LoadTeachData("ideal:" + dir.Path("takes"), o, 1);
  }();
  return data;
}

}  // namespace

TEST_CASE("teach: a vocabulary of four gestures is what the session performs, shows and keeps in its model") {
  bh::TeachSession four(FourGestureData(), QuickConfig());
  REQUIRE(four.vocabulary().size() == 4);
  const json constants = bh::TeachConstants(four.vocabulary());
  REQUIRE(constants["gestures"].size() == 4);
  CHECK(constants["gestures"][3]["key"] == "balance");
  CHECK(constants["world"]["goals"]["balance"]["y"] == 4.5);
  const json performed = four.Perform(static_cast<beckon::Gesture>(3)).Json();
  CHECK(performed["performance"]["gesture"] == "balance");
  CHECK(performed["performance"]["title"] == "balancing hands");
  const json state = four.State();
  REQUIRE(state["gestures"].size() == 4);
  CHECK(state["gestures"][3]["key"] == "balance");
  CHECK(state["gestures"][3]["performed"] == 1);
  CHECK(state["gestures"][3]["shortcut"] == "4");
  CHECK(state["session"]["windows"].contains("balance"));
  // The model keeps the vocabulary (version 7): it loads into a session of the same gestures,
  // and a session of the paper's three refuses it by name.
  const std::vector<std::uint8_t> image = four.Image();
  REQUIRE(image.size() > 6);
  CHECK(image[4] == 7);
  beckon::Vocabulary read;
  REQUIRE(beckon::ReadModelImageVocabulary(image.data(), image.size(), &read) == beckon::Status::kOk);
  CHECK(read.SameAs(four.vocabulary()));
  CHECK(four.LoadImage(image, "four.bkmi").Json()["loaded"] == "four.bkmi");
  bh::TeachSession paper(IdealTeachData(), QuickConfig());
  std::string code;
  try {
    (void)paper.LoadImage(image, "four.bkmi");
  } catch (const bh::TeachError& e) {
    code = e.code();
    CHECK(std::string(e.what()).find("come_closer, go_away, stop, balance") != std::string::npos);
  }
  CHECK(code == "other-vocabulary");
  // The paper's session saves version 6, as before vocabularies; it loads into the paper's
  // session and is refused by the four-gesture one.
  const std::vector<std::uint8_t> old = paper.Image();
  CHECK(old[4] == 6);
  CHECK(paper.LoadImage(old, "paper.bkmi").Json()["loaded"] == "paper.bkmi");
  code.clear();
  try {
    (void)four.LoadImage(old, "paper.bkmi");
  } catch (const bh::TeachError& e) {
    code = e.code();
  }
  CHECK(code == "other-vocabulary");
}
