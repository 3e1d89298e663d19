// Simulated teachers and teaching sessions (issue 9): each teacher does what its definition in
// docs/teach.md ("Simulated people") says, and the few-rewards preset teaches with fewer presses.
#include "people/simulated_teacher.h"

#include <doctest/doctest.h>

#include <cmath>

#include "ideal_teach_data.h"
#include "robot/turtlesim.h"
#include "shared_data.h"

#include <algorithm>
#include <iterator>

namespace bh = beckon::host;

namespace {

beckon::Decision At(float x, float y, float base_x, float base_y) {
  beckon::Decision d;
  d.branch = beckon::Branch::kExtend;
  d.action = beckon::Pose{x, y, 0.0F};
  d.base = beckon::Pose{base_x, base_y, 0.0F};
  return d;
}

bh::TeacherConfig Teacher(bh::TeacherKind kind, double silence = 0.3) {
  bh::TeacherConfig c;
  c.kind = kind;
  c.silence = silence;
  return c;
}

// The paper's goal of one of its three gestures.
const beckon::Goal& TableI(beckon::Gesture g) { return beckon::kTableIGoals[static_cast<std::size_t>(g)]; }

using beckon::test::IdealTeachData;

}  // namespace

TEST_CASE("simulated teachers: the learner's world is the simulator's") {
  CHECK(static_cast<double>(beckon::kTurtlesimHalfExtent) == doctest::Approx(bh::kWorldSize - bh::kSpawnX).epsilon(1e-6));
  CHECK(static_cast<double>(beckon::kTurtlesimHalfExtent) == doctest::Approx(bh::kSpawnX).epsilon(1e-6));
  // An action on the world's edge is reached; one beyond it stops at the wall.
  const bh::Reached edge = bh::ReachedPose(beckon::Pose{beckon::kTurtlesimHalfExtent, 1.0F, 0.0F});
  CHECK(edge.x == doctest::Approx(beckon::kTurtlesimHalfExtent).epsilon(0.005));
  const bh::Reached beyond = bh::ReachedPose(beckon::Pose{13.0F, 0.0F, 0.0F});
  CHECK(beyond.x <= bh::kWorldSize - bh::kSpawnX + 1e-9);
  CHECK(beyond.x > 5.0);
}

TEST_CASE("simulated teachers: perfect is the goal teacher, visible judges the pose it sees") {
  const beckon::Goal& goal = beckon::kTableIGoals[0];  // (3.95, 3.95)
  bh::SimulatedTeacher perfect(Teacher(bh::TeacherKind::kPerfect), 1);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(1.0F, 1.0F, 0.0F, 0.0F), {1.0, 1.0}) == beckon::Reward::kGood);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(0.0F, 0.0F, 1.0F, 1.0F), {0.0, 0.0}) == beckon::Reward::kBad);
  const double gx = static_cast<double>(goal.x);
  const double gy = static_cast<double>(goal.y);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(goal.x + 0.05F, goal.y, 0.0F, 0.0F), {gx + 0.05, gy}) == beckon::Reward::kDone);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(goal.x + 0.3F, goal.y, 0.0F, 0.0F), {gx + 0.3, gy}) == beckon::Reward::kGood);  // 0.1 tolerance
  // "Done" where the robot ends: an action 0.095 from the goal that turtlesim ends 0.103 from it is
  // not done (the simulated session counts "taught" on the reached pose too), but closer than its
  // base; good and bad compare the actions, as the goal teacher of docs/algorithm.md §3 does.
  const bh::Reached short_of = bh::ReachedPose(beckon::Pose{3.883F, 3.883F, 0.0F});
  CHECK(std::hypot(short_of.x - gx, short_of.y - gy) > 0.1);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(3.883F, 3.883F, 0.0F, 0.0F), short_of) == beckon::Reward::kGood);
  CHECK(perfect.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(40.0F, 40.0F, 30.0F, 30.0F), {5.5, 5.5}) == beckon::Reward::kBad);

  bh::TeacherConfig visible_config = Teacher(bh::TeacherKind::kVisible);
  visible_config.tolerance = 0.5;
  bh::SimulatedTeacher visible(visible_config, 1);
  // Against the previous performance of the same gesture (the spawn before the first)...
  CHECK(visible.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(2, 2, 0, 0), {2.0, 2.0}) == beckon::Reward::kGood);
  CHECK(visible.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(1, 1, 0, 0), {1.0, 1.0}) == beckon::Reward::kBad);
  CHECK(visible.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(1.5F, 1.5F, 0, 0), {1.5, 1.5}) == beckon::Reward::kGood);  // closer than (1, 1)
  // ... what the robot reached, not the action (a wall stopped it short), done within 0.5.
  CHECK(visible.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(40, 3.9F, 0, 0), {3.6, 3.9}) == beckon::Reward::kDone);
  // Gestures are judged apart.
  CHECK(visible.Judge(beckon::Gesture::kStop, TableI(beckon::Gesture::kStop), At(1, 1, 0, 0), {1.0, 1.0}) == beckon::Reward::kBad);  // from the spawn: farther from (-3.95, -3.95)
  // An end no visibly closer (within the margin, a pixel by default) is not better: the same
  // end again (a wall held the turtle), and one closer by less than the margin.
  CHECK(visible.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(2, -2, 0, 0), {2.0, -2.0}) == beckon::Reward::kGood);
  CHECK(visible.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(2, -2, 0, 0), {2.0, -2.0}) == beckon::Reward::kBad);
  CHECK(visible.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(2, -2, 0, 0), {2.01, -2.0}) == beckon::Reward::kBad);
  CHECK(visible.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(2, -2, 0, 0), {2.2, -2.0}) == beckon::Reward::kGood);
  bh::TeacherConfig blunt = Teacher(bh::TeacherKind::kVisible);
  blunt.margin = 0.5;
  bh::SimulatedTeacher coarse(blunt, 1);
  CHECK(coarse.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(1, -1, 0, 0), {1.0, -1.0}) == beckon::Reward::kGood);  // 1.41 closer than the spawn
  CHECK(coarse.Judge(beckon::Gesture::kGoAway, TableI(beckon::Gesture::kGoAway), At(1.3F, -1.3F, 0, 0), {1.3, -1.3}) == beckon::Reward::kBad);  // 0.42 closer: not seen
  blunt.margin = -0.1;
  CHECK_THROWS_AS(blunt.Validate(), std::invalid_argument);
}

TEST_CASE("simulated teachers: noisy is silent, flips and leans positive at its rates") {
  const bh::TeacherConfig c = Teacher(bh::TeacherKind::kNoisy);
  bh::SimulatedTeacher noisy(c, 7);
  int silent = 0;
  int given_bad = 0;
  int bad_called_good = 0;
  int given_good = 0;
  int good_called_bad = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    // Alternate a worse and a better outcome: (1, 1), (2, 2), (1, 1), ...
    const bool better = i % 2 == 1;
    const float p = better ? 2.0F : 1.0F;
    const std::optional<beckon::Reward> r = noisy.Judge(beckon::Gesture::kComeCloser, TableI(beckon::Gesture::kComeCloser), At(p, p, 0, 0), {p, p});
    if (!r) {
      ++silent;
      continue;
    }
    if (better) {
      ++given_good;
      good_called_bad += *r == beckon::Reward::kBad ? 1 : 0;
    } else {
      ++given_bad;
      bad_called_good += *r == beckon::Reward::kGood ? 1 : 0;
    }
  }
  // Binomial: 5 standard deviations either side.
  auto near = [](int k, int trials, double p) {
    const double sd = std::sqrt(trials * p * (1 - p));
    return std::fabs(k - trials * p) <= 5 * sd;
  };
  CHECK(near(silent, n, 0.3));
  CHECK(near(good_called_bad, given_good, 0.1));
  CHECK(near(bad_called_good, given_bad, 0.2));
  CHECK_THROWS_AS(bh::SimulatedTeacher(Teacher(bh::TeacherKind::kNoisy, 1.5), 1), std::invalid_argument);
}

TEST_CASE("teaching sessions: seeded, and the few-rewards learner needs fewer presses than the paper's" *
          doctest::test_suite("slow")) {
  bh::SessionConfig paper;
  paper.max_presses = 3000;
  paper.teacher.tolerance = 0.1;  // both judged alike (the default is each learner's own)
  bh::SessionConfig few = paper;
  few.engine.learner = beckon::FewRewardsLearner();
  const bh::SessionResult a = bh::RunTeachingSession(IdealTeachData(), few, 3);
  const bh::SessionResult b = bh::RunTeachingSession(IdealTeachData(), few, 3);
  const bh::SessionResult p = bh::RunTeachingSession(IdealTeachData(), paper, 3);
  for (std::size_t g = 0; g < beckon::kPaperGestures; ++g) {
    CAPTURE(g);
    CHECK(a.gestures[g].presses == b.gestures[g].presses);  // same seed, same session
    CHECK(a.gestures[g].taught);
    CHECK(a.gestures[g].presses >= 3);  // at least the three performances in a row, each "done"
    CHECK(a.gestures[g].presses < p.gestures[g].presses);
  }
  const auto summary = bh::RunTeachingSessions(IdealTeachData(), few, 4, 3, 2);
  CHECK(summary[0].presses.size() == 4);
  CHECK(summary[0].taught == 1.0);
}

TEST_CASE("simulated teacher: pretraining on nine windows warns, on enough of each gesture it does not") {
  beckon::host::Dataset d;
  d.name = "nine";
  for (int i = 0; i < 9; ++i) {
    beckon::host::Sample s;
    s.type = static_cast<beckon::Gesture>(i % 3);
    d.samples.push_back(s);
  }
  const std::string warning = beckon::host::PretrainingWarning(d, 1.0);
  CHECK(warning.find("9 window(s) of nine") != std::string::npos);
  CHECK(warning.find("3 of come closer") != std::string::npos);
  CHECK(warning.find("too few to separate") != std::string::npos);
  for (int i = 0; i < 81; ++i) {
    beckon::host::Sample s;
    s.type = static_cast<beckon::Gesture>(i % 3);
    d.samples.push_back(s);
  }
  CHECK(beckon::host::PretrainingWarning(d, 1.0).empty());
  CHECK_FALSE(beckon::host::PretrainingWarning(d, 0.2).empty());  // 6 of each in the teach split
}

TEST_CASE("simulated teacher: --people one holds back a third of the person's repetitions, never performed while teaching") {
  BECKON_NEEDS_SHARED("msrc12");
  bh::DatasetOptions options;
  options.descriptor.kind = beckon::DescriptorKind::kStatistics;
  static const bh::TeachData data = bh::LoadTeachData(beckon::test::SharedDataDir() + "/msrc12", options, 1);
  const std::vector<std::string> people = bh::PeopleOf(data);
  REQUIRE(people.size() == 10);
  CHECK(people.front() == "p01");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const std::string& person : people) {
      const bh::PersonSplit split = bh::SplitPerson(data, person, seed);
      for (std::size_t g = 0; g < beckon::kPaperGestures; ++g) {
        std::vector<std::size_t> teach = split.teach[g];
        std::vector<std::size_t> held = split.held[g];
        std::sort(teach.begin(), teach.end());
        std::sort(held.begin(), held.end());
        std::vector<std::size_t> both;
        std::set_intersection(teach.begin(), teach.end(), held.begin(), held.end(), std::back_inserter(both));
        CHECK(both.empty());
        const std::size_t n = teach.size() + held.size();
        CHECK(n >= 2);
        CHECK(held.size() == std::max<std::size_t>(1, n / 3));
        for (std::size_t i : teach) CHECK(data.windows[i].person == person);
        for (std::size_t i : held) CHECK(data.windows[i].person == person);
      }
    }
  }
  // A session performs only the person's teaching windows.
  bh::SessionConfig config;
  config.engine.learner = beckon::FewRewardsLearner();
  config.people = bh::People::kOne;
  config.trace = true;
  config.pretrain_epochs = 5;
  const bh::SessionResult r = bh::RunTeachingSession(data, config, 7, "p03");
  const bh::PersonSplit split = bh::SplitPerson(data, "p03", 7);
  REQUIRE_FALSE(r.trace.empty());
  for (const bh::TracedPerformance& p : r.trace) {
    const auto& teach = split.teach[static_cast<std::size_t>(p.gesture)];
    CHECK(std::find(teach.begin(), teach.end(), p.window) != teach.end());
  }
  for (std::size_t g = 0; g < beckon::kPaperGestures; ++g) CHECK(r.gestures[g].held_back == static_cast<int>(split.held[g].size()));
}
