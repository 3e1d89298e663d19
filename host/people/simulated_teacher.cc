// Simulated teachers and teaching sessions (issue 9): see simulated_teacher.h.
#include "people/simulated_teacher.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "experiments/experiment.h"
#include "people/growing_vocabulary.h"
#include "robot/turtlesim.h"

namespace beckon::host {

std::optional<TeacherKind> ParseTeacherKind(const std::string& name) {
  if (name == "perfect") return TeacherKind::kPerfect;
  if (name == "visible") return TeacherKind::kVisible;
  if (name == "noisy") return TeacherKind::kNoisy;
  return std::nullopt;
}

const char* TeacherName(TeacherKind kind) {
  switch (kind) {
    case TeacherKind::kPerfect: return "perfect";
    case TeacherKind::kVisible: return "visible";
    case TeacherKind::kNoisy: return "noisy";
  }
  return "?";
}

void TeacherConfig::Validate() const {
  const double t = Tolerance();
  if (!(t > 0.0 && t <= 5.0)) throw std::invalid_argument("the teacher's tolerance must lie in (0, 5] turtlesim units");
  for (double share : {silence, flip, lean}) {
    if (!(share >= 0.0 && share <= 1.0)) throw std::invalid_argument("the teacher's silence, flip and lean are shares in [0, 1]");
  }
  if (!(margin >= 0.0 && margin <= 5.0)) throw std::invalid_argument("the teacher's margin must lie in [0, 5] turtlesim units");
  if (flip + lean > 1.0) throw std::invalid_argument("the teacher's flip + lean must not exceed 1");
}

SimulatedTeacher::SimulatedTeacher(const TeacherConfig& config, std::uint64_t seed) : config_(config), rng_(seed, 0x7EAC5) {
  config_.Validate();
}

double GoalDistance(const Reached& r, const Goal& goal) {
  return std::hypot(r.x - static_cast<double>(goal.x), r.y - static_cast<double>(goal.y));
}

std::optional<Reward> SimulatedTeacher::Judge(Gesture g, const Goal& goal, const Decision& d, const Reached& reached) {
  const double tolerance = config_.Tolerance();
  if (config_.kind == TeacherKind::kPerfect) {  // docs/algorithm.md §3's goal teacher; "done" where the robot ends
    if (GoalDistance(reached, goal) <= tolerance) return Reward::kDone;
    return GoalError(d.action, goal) < GoalError(d.base, goal) ? Reward::kGood : Reward::kBad;
  }
  Reached& before = previous_[static_cast<std::size_t>(g)];
  const double now_error = GoalDistance(reached, goal);
  const double before_error = GoalDistance(before, goal);
  before = reached;
  Reward r = now_error <= tolerance ? Reward::kDone : (now_error < before_error - config_.margin ? Reward::kGood : Reward::kBad);
  if (config_.kind == TeacherKind::kVisible) return r;
  // Noisy: draw every number in the same order whatever the outcome, so a session's random
  // stream does not depend on earlier outcomes' branches.
  const bool silent = rng_.Uniform01() < static_cast<float>(config_.silence);
  const float u = rng_.Uniform01();
  if (silent) return std::nullopt;
  if (r == Reward::kGood && u < static_cast<float>(config_.flip)) r = Reward::kBad;
  else if (r == Reward::kBad && u < static_cast<float>(config_.flip + config_.lean)) r = Reward::kGood;
  return r;
}

void PretrainForTeaching(GngEngine& engine, const Dataset& dataset, int epochs, double fraction, std::uint64_t seed) {
  if (epochs <= 0) return;
  Rng data_rng(seed, 0x7EAC);
  const Split split = StratifiedSplit(dataset, fraction, data_rng);
  std::vector<std::size_t> order = split.pretrain;
  for (int e = 0; e < epochs; ++e) {
    Shuffle(order, data_rng);
    for (std::size_t i : order) {
      if (engine.Pretrain(dataset.samples[i].scaled) != Status::kOk) {
        throw std::runtime_error("pretraining refused a sample of " + dataset.name);
      }
    }
  }
}

std::string PretrainingWarning(const Dataset& d, double fraction) {
  std::string few;
  std::size_t total = 0;
  for (std::size_t g = 0; g < d.vocabulary.size(); ++g) {
    const auto n = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(d.CountOf(static_cast<Gesture>(g)))));
    total += n;
    if (n < kMinPretrainPerGesture) few += (few.empty() ? "" : ", ") + std::to_string(n) + " of " + d.vocabulary.Title(static_cast<Gesture>(g));
  }
  if (few.empty()) return "";
  return "the GNG is pretrained on " + std::to_string(total) + " window(s) of " + d.name + " (" + few +
         "): too few to separate the gestures, so a node may serve two of them and teaching one overwrites the other; "
         "record at least " + std::to_string(kMinPretrainPerGesture) + " of each gesture";
}

Reached ReachedPose(const beckon::Pose& action) {
  TurtleSim sim;
  const MoveResult move = MoveFromSpawn(sim, kDefaultTurtle, RelativePose{action.x, action.y, action.theta});
  if (move.path.empty()) return {};
  return {move.path.back().x - kSpawnX, move.path.back().y - kSpawnY};
}

std::optional<People> ParsePeople(const std::string& name) {
  if (name == "all") return People::kAll;
  if (name == "one") return People::kOne;
  return std::nullopt;
}
std::optional<Order> ParseOrder(const std::string& name) {
  if (name == "interleaved") return Order::kInterleaved;
  if (name == "blocked") return Order::kBlocked;
  return std::nullopt;
}
const char* PeopleName(People p) { return p == People::kOne ? "one" : "all"; }
const char* OrderName(Order o) { return o == Order::kBlocked ? "blocked" : "interleaved"; }

std::vector<std::string> PeopleOf(const TeachData& data) {
  std::vector<std::string> people;
  for (const GestureWindow& w : data.windows) people.push_back(w.person);
  std::sort(people.begin(), people.end());
  people.erase(std::unique(people.begin(), people.end()), people.end());
  return people;
}

bool PeopleWhoPerformEverything(const TeachData& data) {
  const std::vector<std::string> people = PeopleOf(data);
  if (people.size() < 2) return false;
  const std::size_t gestures = data.dataset.vocabulary.size();
  for (const std::string& person : people) {
    std::array<bool, kMaxGestures> has{};
    for (const GestureWindow& w : data.windows) {
      if (w.person == person) has[static_cast<std::size_t>(w.gesture)] = true;
    }
    const auto end = has.begin() + static_cast<std::ptrdiff_t>(gestures);
    if (std::find(has.begin(), end, false) != end) return false;
  }
  return true;
}

PersonSplit SplitPerson(const TeachData& data, const std::string& person, std::uint64_t seed) {
  PersonSplit out;
  for (std::size_t i = 0; i < data.windows.size(); ++i) {
    if (data.windows[i].person == person) out.teach[static_cast<std::size_t>(data.windows[i].gesture)].push_back(i);
  }
  Rng split(seed, 0x7EAC6);
  for (std::size_t g = 0; g < data.dataset.vocabulary.size(); ++g) {
    std::vector<std::size_t>& of = out.teach[g];
    Shuffle(of, split);
    const std::size_t n = of.size();
    const std::size_t n_held = n >= 2 ? std::max<std::size_t>(1, n / 3) : 0;
    out.held[g].assign(of.end() - static_cast<std::ptrdiff_t>(n_held), of.end());
    of.resize(n - n_held);
  }
  return out;
}

SessionResult RunTeachingSession(const TeachData& data, const SessionConfig& config, std::uint64_t seed,
                                 const std::string& person) {
  const bool one = config.people == People::kOne;
  if (one && person.empty()) throw std::invalid_argument("--people one: a session needs a person");
  // The windows (indices into data.windows) performed while teaching, and those held back.
  const Vocabulary& vocabulary = data.dataset.vocabulary;
  const std::size_t gestures = vocabulary.size();
  std::array<std::vector<std::size_t>, kMaxGestures> windows;
  std::array<std::vector<std::size_t>, kMaxGestures> held;
  if (one) {
    PersonSplit split = SplitPerson(data, person, seed);
    windows = std::move(split.teach);
    held = std::move(split.held);
  } else {
    for (std::size_t i = 0; i < data.windows.size(); ++i) windows[static_cast<std::size_t>(data.windows[i].gesture)].push_back(i);
  }
  // The pretraining data: a stratified share of everyone, or everyone else (the scaling too).
  Dataset others;
  const Dataset* pretrain = &data.dataset;
  double fraction = config.pretrain_fraction;
  if (one) {
    others = PretrainingWithout(data, person);
    pretrain = &others;
    fraction = 1.0;
  }
  const auto first = static_cast<std::size_t>(config.add_after);  // 0: every gesture from the start
  Dataset seen;
  if (first > 0) {  // the gestures to be added have never been seen
    CheckAddAfter(config.add_after, gestures);
    seen = OnlyFirstGestures(*pretrain, first, data.options.scaling);
    pretrain = &seen;
  }

  EngineConfig engine_config = config.engine;
  engine_config.descriptor = pretrain->descriptor;
  auto engine = std::make_unique<GngEngine>();
  if (engine->Init(engine_config, seed) != Status::kOk) throw std::invalid_argument("invalid engine configuration");
  PretrainForTeaching(*engine, *pretrain, config.pretrain_epochs, fraction, seed);

  const TeacherConfig teacher_config = config.teacher.For(config.engine.learner);
  SimulatedTeacher teacher(teacher_config, seed);
  Rng pick(seed, 0x7EAC4);  // which gesture, which window: as the page's buttons pick
  std::array<std::size_t, kMaxGestures> blocked_order{};
  for (std::size_t g = 0; g < gestures; ++g) blocked_order[g] = g;
  if (config.order == Order::kBlocked) {
    Rng order(seed, 0x7EAC7);
    beckon::Shuffle(blocked_order.data(), gestures, order);
  }
  const double tolerance = teacher_config.Tolerance();
  SessionResult result;
  result.person = person;
  std::vector<bool> performed(data.windows.size(), false);
  std::array<int, kMaxGestures> streak{};
  std::array<bool, kMaxGestures> open{};
  for (std::size_t g = 0; g < gestures; ++g) open[g] = !windows[g].empty() && (first == 0 || g < first);
  std::size_t next_added = first;  // add_after: the next gesture to add
  // What the robot does on performances the session did not show it, unrewarded: (held back, right).
  auto after = [&](std::size_t g) {
    std::vector<std::size_t> later = held[g];
    if (!one) {
      for (std::size_t wi : windows[g]) {
        if (!performed[wi]) later.push_back(wi);
      }
    }
    int right = 0;
    for (std::size_t wi : later) {
      const GestureWindow& w = data.windows[wi];
      Decision d;
      if (PushWindow(*engine, w.frames, w.body) != Status::kOk || engine->Decide(&d) != Status::kOk) {
        throw std::runtime_error(w.origin + ": the engine cannot decide");
      }
      right += GoalDistance(ReachedPose(d.action), vocabulary.GoalOf(static_cast<Gesture>(g))) <= tolerance ? 1 : 0;
    }
    return std::make_pair(static_cast<int>(later.size()), right);
  };
  // Silence costs steps but no press: bound the steps too, far above any useful session.
  const long max_steps = 8L * config.max_presses * static_cast<long>(gestures);
  for (long step = 0; step < max_steps; ++step) {
    std::size_t candidates[kMaxGestures];
    std::size_t n = 0;
    for (std::size_t g = 0; g < gestures; ++g) {
      if (open[g]) candidates[n++] = g;
    }
    if (n == 0 && first > 0 && next_added < gestures) {
      if (next_added == first) {  // the first N are done: what they do before anything is added
        for (std::size_t g = 0; g < first; ++g) {
          std::tie(result.gestures[g].held_before, result.gestures[g].before_right) = after(g);
        }
      }
      const std::size_t added = next_added++;
      open[added] = !windows[added].empty();
      if (!open[added]) continue;
      candidates[n++] = added;
    }
    if (n == 0) break;
    std::size_t g = 0;
    if (config.order == Order::kBlocked) {
      for (std::size_t k = gestures; k-- > 0;) {
        if (open[blocked_order[k]]) g = blocked_order[k];
      }
    } else {
      g = candidates[pick.Below(static_cast<std::uint32_t>(n))];
    }
    const auto& of = windows[g];
    const std::size_t wi = of[of.size() == 1 ? 0 : pick.Below(static_cast<std::uint32_t>(of.size()))];
    const GestureWindow& w = data.windows[wi];
    performed[wi] = true;
    if (PushWindow(*engine, w.frames, w.body) != Status::kOk) throw std::runtime_error(w.origin + ": a frame was refused");
    Decision d;
    if (engine->Decide(&d) != Status::kOk) throw std::runtime_error(w.origin + ": the engine cannot decide");
    const Reached reached = ReachedPose(d.action);
    const Goal& goal = vocabulary.GoalOf(static_cast<Gesture>(g));
    GestureOutcome& out = result.gestures[g];
    ++out.performances;
    const std::optional<Reward> r = teacher.Judge(static_cast<Gesture>(g), goal, d, reached);
    if (r) {
      if (engine->Reward(*r) != Status::kOk) throw std::runtime_error("the engine refused a reward");
      ++out.presses;
    }
    const double distance = GoalDistance(reached, goal);
    streak[g] = distance <= tolerance ? streak[g] + 1 : 0;
    if (streak[g] >= config.taught_streak) {
      out.taught = true;
      open[g] = false;
    } else if (out.presses >= config.max_presses) {
      open[g] = false;
    }
    if (config.trace) result.trace.push_back({step, static_cast<Gesture>(g), wi, d, r, reached, distance, out.presses, out.taught});
  }
  for (std::size_t g = 0; g < gestures; ++g) {
    if (!result.gestures[g].taught) result.gestures[g].presses = config.max_presses;
  }
  // After: what the robot does on performances the session did not show it, unrewarded.
  for (std::size_t g = 0; g < gestures; ++g) {
    std::tie(result.gestures[g].held_back, result.gestures[g].after_right) = after(g);
  }
  return result;
}

namespace {
double Quantile(const std::vector<int>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  // Linear interpolation between closest ranks (numpy's default).
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}
}  // namespace

std::vector<GestureSummary> RunTeachingSessions(const TeachData& data, const SessionConfig& config,
                                                              int runs, std::uint64_t seed, int threads,
                                                              const std::function<void(int)>& progress,
                                                              std::vector<SessionResult>* sessions) {
  if (runs < 1) throw std::invalid_argument("runs must be at least 1");
  std::vector<std::string> people = config.people == People::kOne ? PeopleOf(data) : std::vector<std::string>{};
  if (config.people == People::kOne && !PeopleWhoPerformEverything(data)) {
    throw std::runtime_error(data.dataset.name + ": --people one needs recordings of two people or more (MSRC-12's _pNN files), "
                             "each performing every gesture; found " + std::to_string(people.size()) + " people");
  }
  if (!config.person.empty()) {  // every session is this person
    if (config.people != People::kOne) throw std::invalid_argument("--person needs --people one");
    if (std::find(people.begin(), people.end(), config.person) == people.end()) {
      throw std::runtime_error(data.dataset.name + ": no window of person " + config.person);
    }
    people = {config.person};
  }
  std::vector<SessionResult> results(static_cast<std::size_t>(runs));
  std::atomic<int> next{0};
  std::atomic<int> finished{0};
  std::mutex error_mutex;
  std::string error;
  int reported = 0;
  // Every thread takes the next session; the calling thread also reports progress.
  auto worker = [&](bool reporter) {
    for (int i = next++; i < runs; i = next++) {
      try {
        const std::string person = people.empty() ? std::string() : people[static_cast<std::size_t>(i) % people.size()];
        results[static_cast<std::size_t>(i)] = RunTeachingSession(data, config, seed + static_cast<std::uint64_t>(i), person);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = e.what();
      }
      ++finished;
      if (reporter && progress && finished.load() > reported) progress(reported = finished.load());
    }
  };
  const int n = std::max(1, std::min(threads, runs));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker, false);
  worker(true);
  for (std::thread& t : pool) t.join();
  if (progress && finished.load() > reported) progress(finished.load());
  if (!error.empty()) throw std::runtime_error(error);

  std::vector<GestureSummary> summary(data.dataset.vocabulary.size());
  for (std::size_t g = 0; g < summary.size(); ++g) {
    GestureSummary& s = summary[g];
    int taught = 0;
    long held_back = 0;
    long right = 0;
    long held_before = 0;
    long before_right = 0;
    for (const SessionResult& r : results) {
      s.presses.push_back(r.gestures[g].presses);
      taught += r.gestures[g].taught ? 1 : 0;
      held_back += r.gestures[g].held_back;
      right += r.gestures[g].after_right;
      held_before += r.gestures[g].held_before;
      before_right += r.gestures[g].before_right;
    }
    if (held_back > 0) s.after = static_cast<double>(right) / static_cast<double>(held_back);
    if (held_before > 0) s.after_before_additions = static_cast<double>(before_right) / static_cast<double>(held_before);
    std::sort(s.presses.begin(), s.presses.end());
    s.median = Quantile(s.presses, 0.5);
    s.p90 = Quantile(s.presses, 0.9);
    s.taught = static_cast<double>(taught) / static_cast<double>(runs);
  }
  if (sessions != nullptr) *sessions = std::move(results);
  return summary;
}

void WriteTeachingTrace(std::ostream& out, const std::vector<SessionResult>& sessions, std::uint64_t seed,
                        const Vocabulary& vocabulary) {
  out << "session_seed,step,gesture,node,source,branch,follows,action_x,action_y,action_theta,base_x,base_y,"
         "reached_x,reached_y,goal_distance,reward,presses,taught\n";
  out << std::setprecision(6);
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    for (const TracedPerformance& p : sessions[i].trace) {
      const Decision& d = p.decision;
      out << seed + i << ',' << p.step << ',' << vocabulary.Key(p.gesture) << ',' << d.node << ',' << d.source << ','
          << BranchName(d.branch) << ',' << (d.follows ? 1 : 0) << ',' << d.action.x << ',' << d.action.y << ','
          << d.action.theta << ',' << d.base.x << ',' << d.base.y << ',' << p.reached.x << ',' << p.reached.y << ','
          << p.goal_distance << ',' << (p.reward ? RewardName(*p.reward) : "silent") << ',' << p.presses << ','
          << (p.taught ? 1 : 0) << '\n';
    }
  }
}

}  // namespace beckon::host
