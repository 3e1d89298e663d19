// One "done" tolerance per learner (issue 23, item 2): the learner's DoneTolerance is what the
// page's state shows, what the automatic teacher and goal_teacher use, what the simulated
// teachers default to, and what docs/teach.md says.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "people/simulated_teacher.h"
#include "teach/teach.h"
#include "beckon/teacher.h"
#include "ideal_teach_data.h"
#include "run_cli.h"
#include "temp_dir.h"

namespace bh = beckon::host;
using nlohmann::json;

namespace {

using beckon::test::IdealTeachData;

struct Learner {
  const char* preset;
  beckon::LearnerConfig config;
  double documented;  // the value docs/teach.md gives
};
const Learner kLearners[] = {{"paper", beckon::LearnerConfig{}, 0.1}, {"few-rewards", beckon::FewRewardsLearner(), 1.0}};

bool Near(double a, double b) { return std::fabs(a - b) < 1e-6; }

}  // namespace

TEST_CASE("one tolerance: the learner's step length, as docs/teach.md says with the reason") {
  std::ifstream in(std::string(BECKON_SOURCE_DIR) + "/docs/teach.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE_FALSE(doc.empty());
  CHECK(doc.find("**1 unit** under `few-rewards`") != std::string::npos);
  CHECK(doc.find("**0.1** under `--preset paper`") != std::string::npos);
  CHECK(doc.find("The reason:") != std::string::npos);
  for (const Learner& l : kLearners) {
    CAPTURE(l.preset);
    CHECK(Near(beckon::DoneTolerance(l.config), l.documented));
    CHECK(beckon::DoneTolerance(l.config) == l.config.step_len);
  }
}

TEST_CASE("one tolerance: the page's state, the automatic teacher and goal_teacher use the learner's") {
  for (const Learner& l : kLearners) {
    CAPTURE(l.preset);
    bh::TeachConfig config;
    config.seed = 1;
    config.pretrain_epochs = 5;
    config.engine.learner = l.config;
    bh::TeachSession session(IdealTeachData(), config);
    const json answer = session.Perform(beckon::Gesture::kComeCloser).Json();
    const json& state = answer["state"];
    const double tolerance = beckon::DoneTolerance(l.config);
    CHECK(Near(state["world"]["tolerance"].get<double>(), tolerance));
    CHECK(Near(state["auto"]["tolerance"].get<double>(), tolerance));
    // goal_teacher says done exactly when the action is within that tolerance.
    const json& teacher = answer["performance"]["goal_teacher"];
    CHECK((teacher["reward"].get<int>() == 0) == (teacher["error"].get<double>() <= tolerance));
    // The automatic teacher cannot be given another one.
    CHECK_THROWS_AS(session.SetAuto(false, std::nullopt, tolerance + 0.25), bh::TeachError);
    CHECK(session.SetAuto(false, std::nullopt, tolerance).Json()["auto"]["tolerance"].get<double>() == doctest::Approx(tolerance));
  }
}

TEST_CASE("one tolerance: every simulated teacher defaults to the learner's, and --tolerance still sets another") {
  for (const Learner& l : kLearners) {
    CAPTURE(l.preset);
    for (bh::TeacherKind kind : {bh::TeacherKind::kPerfect, bh::TeacherKind::kVisible, bh::TeacherKind::kNoisy}) {
      bh::TeacherConfig c;
      c.kind = kind;
      CHECK(Near(c.For(l.config).Tolerance(), beckon::DoneTolerance(l.config)));
      c.tolerance = 0.5;
      CHECK(Near(c.For(l.config).Tolerance(), 0.5));
    }
  }
  const beckon::test::TempDir dir;
  for (const Learner& l : kLearners) {
    for (const char* teacher : {"perfect", "visible", "noisy"}) {
      CAPTURE(l.preset);
      CAPTURE(teacher);
      const beckon::test::CliResult r = beckon::test::RunCli(std::string("teach --simulate ") + teacher + " --preset " + l.preset +
                                                                 " --runs 1 --max-presses 30 --json --out " + dir.Path("sim"),
                                                             dir);
      CAPTURE(r.err);
      REQUIRE(r.status == 0);
      CHECK(Near(json::parse(r.out)["tolerance"].get<double>(), beckon::DoneTolerance(l.config)));
    }
  }
}
