// The state of a teaching session as the page and the terminal show it (docs/teach.md): built
// once per revision and shared by every answer and GET /api/state.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "beckon/options.h"
#include "experiments/experiment.h"
#include "teach/teach.h"
#include "teach/teach_internal.h"
#include "teach/teach_live.h"

namespace beckon::host {

using namespace teach_detail;

namespace {

constexpr std::size_t kShownHistory = 30;

}  // namespace

const char* RewardName(beckon::Reward r) {
  switch (r) {
    case beckon::Reward::kBad: return "bad";
    case beckon::Reward::kDone: return "done";
    case beckon::Reward::kGood: return "good";
    case beckon::Reward::kUnset: break;
  }
  return "unset";
}

std::string TeachAnswer::Text() const {
  std::string text = body.dump();  // an object: "{...}"
  text.pop_back();
  if (performance) {
    if (text.size() > 1) text += ',';
    text += "\"performance\":";
    text += *performance;
  }
  if (text.size() > 1) text += ',';
  text += "\"state\":";
  text += *state;
  text += '}';
  return text;
}

nlohmann::json TeachAnswer::Json() const { return nlohmann::json::parse(Text()); }

std::shared_ptr<const std::string> TeachSession::StateText() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return StateTextLocked();
}

nlohmann::json TeachSession::State() const { return nlohmann::json::parse(*StateText()); }

std::shared_ptr<const std::string> TeachSession::StateTextLocked() const {
  const std::uint64_t revision = revision_.load();  // read first: a change while building rebuilds next time
  if (state_text_ && state_revision_ == revision) return state_text_;
  nlohmann::json state = StateLocked();
  state["revision"] = revision;
  // The large members are written as text after the rest, not copied into its DOM first.
  std::string text = state.dump();
  text.pop_back();  // the object's '}'
  text += ",\"last\":";
  AppendLastLocked(text);
  text += ",\"history\":[";
  const std::size_t first = history_.size() > kShownHistory ? history_.size() - kShownHistory : 0;
  for (std::size_t i = first; i < history_.size(); ++i) {
    if (i > first) text += ',';
    text += history_[i];
  }
  text += "],\"gng\":";
  text += GngTextLocked();
  text += '}';
  state_text_ = std::make_shared<const std::string>(std::move(text));
  state_revision_ = revision;
  return state_text_;
}

void TeachSession::AppendLastLocked(std::string& out) const {
  if (!last_text_) {
    out += "null";
    return;
  }
  out += *last_text_;
  if (last_ && last_->reward) {  // the reward joins the performance's object
    out.pop_back();
    out += ",\"reward\":";
    AppendNumber(out, *last_->reward);
    out += '}';
  }
}

nlohmann::json WorldJson(const Vocabulary& vocabulary) {
  nlohmann::json goals = nlohmann::json::object();
  for (std::size_t g = 0; g < vocabulary.size(); ++g) {
    const Goal& goal = vocabulary.GoalOf(static_cast<Gesture>(g));
    goals[vocabulary.Key(static_cast<Gesture>(g))] = {
        {"x", R4(goal.x)}, {"y", R4(goal.y)}, {"theta", R4(goal.theta)}, {"abs_x", R4(kSpawnX + static_cast<double>(goal.x))},
        {"abs_y", R4(kSpawnY + static_cast<double>(goal.y))}};
  }
  return {{"size", R4(kWorldSize)},
          {"pixels", kWorldPixels},
          {"pixels_per_unit", kPixelsPerUnit},
          {"spawn", {{"x", kSpawnX}, {"y", kSpawnY}, {"theta", 0.0}}},
          {"background", {kBackground.r, kBackground.g, kBackground.b}},
          {"pen", {kDefaultPenColor.r, kDefaultPenColor.g, kDefaultPenColor.b}},
          {"pen_width", kDefaultPenWidth_px},
          {"goals", goals}};
}

nlohmann::json TeachConstants(const Vocabulary& vocabulary) {
  nlohmann::json gestures = nlohmann::json::array();
  for (std::size_t g = 0; g < vocabulary.size(); ++g) {
    gestures.push_back({{"key", vocabulary.Key(static_cast<Gesture>(g))}, {"title", vocabulary.Title(static_cast<Gesture>(g))}});
  }
  // The simulated visible person's eye (people/simulated_teacher.h): how much closer is closer,
  // and how many ends in a row within the tolerance make a gesture taught.
  return {{"world", WorldJson(vocabulary)},
          {"gestures", gestures},
          {"person", {{"margin", TeacherConfig{}.margin}, {"streak", SessionConfig{}.taught_streak}}}};
}

nlohmann::json TeachSession::StateLocked() const {
  const auto& model = engine_->model();
  const auto& actions = model.actions();
  const EngineConfig& cfg = engine_->config();

  nlohmann::json state;

  const Vocabulary& vocab = vocabulary();
  std::array<std::size_t, kMaxGestures> windows{};
  for (const GestureWindow& w : data_.windows) ++windows[static_cast<std::size_t>(w.gesture)];
  nlohmann::json wcount = nlohmann::json::object();
  for (std::size_t g = 0; g < vocab.size(); ++g) wcount[vocab.Key(static_cast<Gesture>(g))] = windows[g];
  state["session"] = {
      {"dataset", data_.dataset.name},
      {"samples", data_.dataset.samples.size()},
      {"recordings", data_.recordings},
      {"windows", wcount},
      {"seed", config_.seed},
      {"radius", RadiusName(cfg.learner.radius)},
      {"rule", options::Spell(options::kRule, cfg.learner.rule)},
      {"preset", config_.preset},
      {"step_len", R4(cfg.learner.step_len)},
      {"delta_max_deg", R4(static_cast<double>(cfg.learner.delta_max_rad) * 180.0 / kPi)},
      {"pretrain_epochs", config_.pretrain_epochs},
      {"model_file", config_.model_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(config_.model_path)},
      {"note", model_note_},
  };

  state["world"] = WorldJson(vocabulary());
  state["world"]["tolerance"] = R4(DoneTolerance(cfg.learner));

  const std::optional<host::TurtlePose> pose = sim_.GetPose(kDefaultTurtle);
  state["robot"] = {{"pose", pose ? PoseJson(*pose) : PoseJson(host::TurtlePose{kSpawnX, kSpawnY, 0.0, 0.0, 0.0})}};

  const bool pending = engine_->has_pending() && last_ && !last_->rewarded;
  state["pending"] = pending;
  state["undo"] = {{"available", undo_.size()}};
  state["live"] = live_ ? LiveStateLocked() : nlohmann::json(nullptr);
  // What each reward button will do with the pending decision, in words.
  if (pending) {
    const Decision& d = last_->decision;
    const bool retrain = cfg.learner.retrain_on_miss;
    if (d.branch == Branch::kTrained) {
      state["buttons"] = {{"good", "keeps the trained action (nothing changes)"},
                          {"bad", retrain ? "this node learns again from its trained action" : "nothing changes: the node is trained (undo takes back a done)"},
                          {"done", "keeps the trained action"}};
    } else {
      state["buttons"] = {{"good", "keeps this action and goes on from it"},
                          {"bad", cfg.learner.rule == UpdateRule::kMonotone ? "keeps the node's last good action and tries another direction"
                                                                             : "records this action as rejected and tries another direction"},
                          {"done", "this node keeps this action for good"}};
    }
  } else {
    state["buttons"] = nullptr;
  }

  // The reference node of the last performance, as it is now.
  if (last_ && last_->decision.node != kNoNode && model.alive(last_->decision.node)) {
    const NodeIndex n = last_->decision.node;
    NodeIndex members[kMaxNodes];
    const std::size_t count = model.NeighbourhoodOf(n, cfg.learner, members);
    nlohmann::json nb = nlohmann::json::array();
    for (std::size_t i = 0; i < count; ++i) {
      const NodeIndex m = members[i];
      nb.push_back({{"node", m}, {"q", R4(actions.q(m))}, {"reward", RewardName(actions.reward(m))},
                    {"trained", actions.trained(m)}, {"action", PoseJson(actions.pose(m))}});
    }
    // What was stored against where the robot really ended (a wall stops it short).
    const beckon::Pose& stored = actions.pose(n);
    const Reached& reached = last_->reached;
    const double gap = std::hypot(static_cast<double>(stored.x) - reached.x, static_cast<double>(stored.y) - reached.y);
    // Only a rewarded trial can be compared with what the node stores: before its reward the
    // trial is not stored at all (no warning then), and the reason must be the true one.
    const bool differs = last_->rewarded && gap > 0.05;
    const beckon::Pose& tried = last_->decision.action;
    const bool stored_is_tried = std::hypot(static_cast<double>(stored.x - tried.x), static_cast<double>(stored.y - tried.y)) <= 0.05;
    const bool has_action = std::hypot(static_cast<double>(stored.x), static_cast<double>(stored.y)) > 1e-6 || actions.trained(n);
    std::string why;
    if (stored_is_tried && last_->hit_wall) {
      why = "a wall stopped the robot short of it";
    } else if (!has_action) {
      why = "the node has no good action yet (the start pose)";
    } else if (stored_is_tried) {
      why = "the turtle ends a little short of an action";
    } else {
      why = "the node kept its last good action";
    }
    state["reference"] = {{"node", n},
                          {"q", R4(actions.q(n))},
                          {"reward", RewardName(actions.reward(n))},
                          {"trained", actions.trained(n)},
                          {"action", PoseJson(actions.pose(n))},
                          {"stored", {{"x", R4(stored.x)}, {"y", R4(stored.y)}}},
                          {"reached", {{"x", R4(reached.x)}, {"y", R4(reached.y)}}},
                          {"stored_differs", differs},
                          {"stored_note", differs ? "the stored action (" + Fixed2(stored.x) + ", " + Fixed2(stored.y) +
                                                        ") is not where the robot ended (" + Fixed2(reached.x) + ", " +
                                                        Fixed2(reached.y) + "): " + why
                                                  : std::string()},
                          {"neighbourhood", nb}};
  } else {
    state["reference"] = nullptr;
  }

  nlohmann::json gestures = nlohmann::json::array();
  for (std::size_t k = 0; k <= vocab.size(); ++k) {
    const std::size_t g = k == vocab.size() ? kUnlabelled : k;  // the unlabelled row last
    const auto& c = counts_[g];
    if (g == kUnlabelled) {
      if (c[0] == 0) break;
      gestures.push_back({{"key", nullptr}, {"title", "unlabelled recordings"}, {"performed", c[0]}, {"good", c[1]},
                          {"bad", c[2]}, {"done", c[3]}});
      break;
    }
    const auto gesture = static_cast<Gesture>(g);
    nlohmann::json row = {{"key", vocab.Key(gesture)}, {"title", vocab.Title(gesture)}, {"shortcut", std::to_string(g + 1)},
                          {"windows", windows[g]}, {"performed", c[0]}, {"good", c[1]}, {"bad", c[2]}, {"done", c[3]},
                          {"goal", state["world"]["goals"][vocab.Key(gesture)]}};
    if (has_probe_[g]) {
      const NodeIndex n = model.Reference(ScaleDescriptor(probe_raw_[g], cfg.descriptor));
      if (n != kNoNode) {
        row["node"] = n;
        row["action"] = PoseJson(actions.pose(n));
        row["q"] = R4(actions.q(n));
        row["reward"] = RewardName(actions.reward(n));
        row["trained"] = actions.trained(n);
        row["error"] = R4(GoalError(actions.pose(n), vocab.GoalOf(gesture)));
      }
    }
    gestures.push_back(row);
  }
  state["gestures"] = gestures;

  std::uint32_t good = 0;
  std::uint32_t bad = 0;
  std::uint32_t done = 0;
  for (const auto& c : counts_) {
    good += c[1];
    bad += c[2];
    done += c[3];
  }
  state["rewards"] = {{"good", good}, {"bad", bad}, {"done", done}, {"episodes", episodes_}};
  state["auto"] = {{"on", auto_on_},
                   {"rate_hz", auto_rate_hz_},
                   {"tolerance", R4(auto_tolerance_)},
                   {"episodes", auto_episodes_},
                   {"finished", auto_finished_}};

  return state;
}

const std::string& TeachSession::GngTextLocked() const {
  // The picture depends on the model alone: rebuilt only when its bytes changed (a reward, an
  // undo, a load, a reset), not for a decision.
  // (The model's other member, the last decision's nearest nodes, changes with every decision.)
  const auto& model = engine_->model();
  const auto& gng = model.gng();
  const auto& actions = model.actions();
  const auto* gng_bytes = reinterpret_cast<const unsigned char*>(&gng);
  const auto* action_bytes = reinterpret_cast<const unsigned char*>(&actions);
  if (gng_model_.size() == sizeof(gng) + sizeof(actions) && std::memcmp(gng_model_.data(), gng_bytes, sizeof(gng)) == 0 &&
      std::memcmp(gng_model_.data() + sizeof(gng), action_bytes, sizeof(actions)) == 0) {
    return gng_text_;
  }

  // The GNG: a 2-D PCA projection of the alive nodes' weights, with edges.
  std::vector<NodeIndex> ids;
  for (std::size_t i = 0; i < gng.capacity(); ++i) {
    if (gng.alive(i)) ids.push_back(static_cast<NodeIndex>(i));
  }
  const auto n = static_cast<Eigen::Index>(ids.size());
  const Eigen::Index dim = static_cast<Eigen::Index>(kDescriptorDim);
  Eigen::MatrixXd x(n, dim);
  for (Eigen::Index r = 0; r < n; ++r) x.row(r) = gng.weight(ids[static_cast<std::size_t>(r)]).cast<double>().transpose();
  Eigen::MatrixXd proj = Eigen::MatrixXd::Zero(n, 2);
  double explained[2] = {0.0, 0.0};
  if (n >= 2) {
    const Eigen::RowVectorXd mean = x.colwise().mean();
    const Eigen::MatrixXd centred = x.rowwise() - mean;
    const Eigen::MatrixXd cov = centred.transpose() * centred / static_cast<double>(n - 1);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    Eigen::MatrixXd basis(dim, 2);
    basis.col(0) = es.eigenvectors().col(dim - 1);
    basis.col(1) = es.eigenvectors().col(dim - 2);
    // Eigenvectors have no sign: keep the one closest to the previous picture (or, the first
    // time, the one whose largest component is positive), so the plot does not flip.
    for (Eigen::Index k = 0; k < 2; ++k) {
      double sign = 1.0;
      if (pca_prev_.size() == static_cast<std::size_t>(2 * dim)) {
        double dot = 0.0;
        for (Eigen::Index i = 0; i < dim; ++i) dot += pca_prev_[static_cast<std::size_t>(k * dim + i)] * basis(i, k);
        sign = dot < 0.0 ? -1.0 : 1.0;
      } else {
        Eigen::Index arg = 0;
        basis.col(k).cwiseAbs().maxCoeff(&arg);
        sign = basis(arg, k) < 0.0 ? -1.0 : 1.0;
      }
      basis.col(k) *= sign;
    }
    pca_prev_.assign(static_cast<std::size_t>(2 * dim), 0.0);
    for (Eigen::Index k = 0; k < 2; ++k) {
      for (Eigen::Index i = 0; i < dim; ++i) pca_prev_[static_cast<std::size_t>(k * dim + i)] = basis(i, k);
    }
    proj = centred * basis;
    const double total = es.eigenvalues().sum();
    if (total > 0.0) {
      explained[0] = es.eigenvalues()(dim - 1) / total;
      explained[1] = es.eigenvalues()(dim - 2) / total;
    }
  }
  // Written straight to text: a DOM of its ~2,000 values cost more than everything else a
  // request does. Same members, in the order nlohmann would sort them.
  std::string& out = gng_text_;
  out.clear();
  out += "{\"capacity\":";
  AppendNumber(out, gng.capacity());
  out += ",\"edges\":[";
  bool first = true;
  for (NodeIndex a : ids) {
    gng.ForEachNeighbour(a, [&](NodeIndex b) {
      if (b >= a) return;
      out += first ? "[" : ",[";
      first = false;
      AppendNumber(out, b);
      out += ',';
      AppendNumber(out, a);
      out += ']';
    });
  }
  out += "],\"explained\":[";
  AppendNumber(out, R4(explained[0]));
  out += ',';
  AppendNumber(out, R4(explained[1]));
  out += "],\"inputs\":";
  AppendNumber(out, gng.num_inputs());
  out += ",\"nodes\":[";
  std::size_t trained = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const NodeIndex id = ids[static_cast<std::size_t>(r)];
    const beckon::Pose& p = actions.pose(id);
    const beckon::Reward rw = actions.reward(id);
    const bool has_direction = rw != beckon::Reward::kUnset && (p.x != 0.0F || p.y != 0.0F);
    if (actions.trained(id)) ++trained;
    out += r == 0 ? "{\"action\":{\"theta\":" : ",{\"action\":{\"theta\":";
    AppendNumber(out, R4(p.theta));
    out += ",\"x\":";
    AppendNumber(out, R4(p.x));
    out += ",\"y\":";
    AppendNumber(out, R4(p.y));
    out += "},\"dir\":";
    if (has_direction) {
      AppendNumber(out, R4(std::atan2(static_cast<double>(p.y), static_cast<double>(p.x)) * 180.0 / kPi));
    } else {
      out += "null";
    }
    out += ",\"id\":";
    AppendNumber(out, id);
    out += ",\"p\":[";
    AppendNumber(out, R4(proj(r, 0)));
    out += ',';
    AppendNumber(out, R4(proj(r, 1)));
    out += "],\"q\":";
    AppendNumber(out, R4(actions.q(id)));
    out += ",\"reward\":\"";
    out += RewardName(rw);
    out += "\",\"trained\":";
    out += actions.trained(id) ? "true" : "false";
    out += '}';
  }
  out += "],\"trained\":";
  AppendNumber(out, trained);
  out += '}';
  gng_model_.assign(gng_bytes, gng_bytes + sizeof(gng));
  gng_model_.insert(gng_model_.end(), action_bytes, action_bytes + sizeof(actions));
  return gng_text_;
}

}  // namespace beckon::host
