#include "config_text.h"

#include <cstdio>
#include <functional>
#include <stdexcept>

#include "beckon/options.h"
#include "options.h"

namespace beckon::cli {
namespace {

constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

const char* OnOff(bool b) { return b ? "on" : "off"; }


/// One option: how to show the setting it controls, and how to make `to` agree with `from`.
struct Setting {
  const char* option;
  std::function<std::string(const EngineConfig&)> show;
  std::function<void(EngineConfig& to, const EngineConfig& from)> copy;
};

#define BECKON_SETTING(opt, field, show_expr)                                                      \
  Setting {                                                                                        \
    opt, [](const EngineConfig& c) { return std::string(show_expr); },                           \
        [](EngineConfig& to, const EngineConfig& from) { to.field = from.field; }                  \
  }

const std::vector<Setting>& Settings() {
  static const std::vector<Setting> settings = {
      BECKON_SETTING("--radius", learner.radius, options::Spell(options::kRadius, c.learner.radius)),
      BECKON_SETTING("--medium", learner.medium, options::Spell(options::kMedium, c.learner.medium)),
      BECKON_SETTING("--delta-max-deg", learner.delta_max_rad,
                     Number(static_cast<double>(c.learner.delta_max_rad) * kDegreesPerRadian)),
      BECKON_SETTING("--step-len", learner.step_len, Number(static_cast<double>(c.learner.step_len))),
      BECKON_SETTING("--strict-q", learner.strict_q, OnOff(c.learner.strict_q)),
      BECKON_SETTING("--retrain-on-miss", learner.retrain_on_miss, OnOff(c.learner.retrain_on_miss)),
      BECKON_SETTING("--init-heading", learner.init_heading, options::Spell(options::kInitHeading, c.learner.init_heading)),
      BECKON_SETTING("--rule", learner.rule, options::Spell(options::kRule, c.learner.rule)),
      BECKON_SETTING("--spread", learner.spread, options::Spell(options::kSpread, c.learner.spread)),
      BECKON_SETTING("--search", learner.search, options::Spell(options::kSearch, c.learner.search)),
      BECKON_SETTING("--region-settle", learner.region_settle, Number(static_cast<double>(c.learner.region_settle))),
      BECKON_SETTING("--region-widen", learner.region_widen, Number(static_cast<double>(c.learner.region_widen))),
      BECKON_SETTING("--step-growth", learner.step_growth, Number(static_cast<double>(c.learner.step_growth))),
      BECKON_SETTING("--step-shrink", learner.step_shrink, Number(static_cast<double>(c.learner.step_shrink))),
      BECKON_SETTING("--step-min", learner.step_min, Number(static_cast<double>(c.learner.step_min))),
      BECKON_SETTING("--step-max", learner.step_max, Number(static_cast<double>(c.learner.step_max))),
      BECKON_SETTING("--world", learner.world_half_extent, c.learner.world_half_extent > 0.0F ? "turtlesim" : "none"),
      BECKON_SETTING("--eps-b", gng.eps_b, Number(static_cast<double>(c.gng.eps_b))),
      BECKON_SETTING("--eps-n", gng.eps_n, Number(static_cast<double>(c.gng.eps_n))),
      BECKON_SETTING("--lambda", gng.lambda, Number(c.gng.lambda)),
      BECKON_SETTING("--alpha", gng.alpha, Number(static_cast<double>(c.gng.alpha))),
      BECKON_SETTING("--beta", gng.beta, Number(static_cast<double>(c.gng.beta))),
      BECKON_SETTING("--max-age", gng.max_age, Number(c.gng.max_age)),
      BECKON_SETTING("--error-decay", gng.decay, options::Spell(options::kErrorDecay, c.gng.decay)),
      BECKON_SETTING("--removal", gng.removal, options::Spell(options::kRemoval, c.gng.removal)),
      BECKON_SETTING("--growth", gng.growth, options::Spell(options::kGrowth, c.gng.growth)),
      BECKON_SETTING("--evolution", descriptor.evolution, options::Spell(options::kEvolution, c.descriptor.evolution)),
      BECKON_SETTING("--evolution-steps", descriptor.evolution_steps, Number(c.descriptor.evolution_steps)),
      BECKON_SETTING("--descriptor-frame", descriptor.frame, options::Spell(options::kDescriptorFrame, c.descriptor.frame)),
      BECKON_SETTING("--descriptor", descriptor.kind, options::Spell(options::kDescriptor, c.descriptor.kind)),
  };
  return settings;
}

#undef BECKON_SETTING

}  // namespace

std::vector<OptionDifference> OptionDifferences(const EngineConfig& model, const EngineConfig& options) {
  std::vector<OptionDifference> out;
  EngineConfig rest = options;  // the options' config with every option-set field made to agree
  for (const Setting& s : Settings()) {
    const std::string a = s.show(model);
    const std::string b = s.show(options);
    if (a != b) out.push_back({s.option, std::string(s.option) + " " + a + " (model) vs " + b + " (options)"});
    s.copy(rest, model);
  }
  const std::string raw = ConfigDifference(model, rest);
  if (!raw.empty()) out.push_back({"", raw});
  return out;
}

std::string JoinDifferences(const std::vector<OptionDifference>& differences) {
  std::string out;
  for (const OptionDifference& d : differences) out += (out.empty() ? "" : "; ") + d.text;
  return out;
}

std::vector<OptionDifference> RequireExplicitOptionsMatch(const CLI::App& cmd, const EngineConfig& model,
                                                          const EngineConfig& options, const std::string& path) {
  std::vector<OptionDifference> contradicted;
  std::vector<OptionDifference> overridden;
  for (OptionDifference& d : OptionDifferences(model, options)) {
    const bool given = !d.option.empty() && cmd.count(d.option) > 0;
    (given ? contradicted : overridden).push_back(std::move(d));
  }
  if (!contradicted.empty()) {
    throw std::runtime_error(path + ": the model was learned with other settings: " + JoinDifferences(contradicted) +
                             ". A model keeps its own settings: leave these options out, or use another model file");
  }
  return overridden;
}

}  // namespace beckon::cli
