// beckon bench: timing figures of the core and of the whole protocol, as JSON.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "beckon/engine.h"
#include "beckon/host/experiment.h"
#include "commands.h"
#include "options.h"

namespace beckon::cli {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Defeats dead-code elimination of benchmarked results.
volatile float g_sink = 0.0F;

}  // namespace

void AddBench(CLI::App& app) {
  struct Args {
    bool json = false;
    int runs = 100;
    std::vector<std::string> data{"ideal"};
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Timing figures: descriptor_ns (one 150-frame window), gng_step_ns (nearest + step at 100 nodes,\n"
      "20-D), engine_step_ns (push 150 frames, decide, reward) and protocol_s (the full protocol, 100\n"
      "runs x six learners, per dataset). Release builds only give meaningful numbers.\n\n"
      "Example:  beckon bench --json\n"
      "          beckon bench --json --data ideal,../shared/data/msrc12");
  cmd->add_flag("--json", args->json, "print one JSON object instead of text");
  cmd->add_option("--runs", args->runs, "protocol runs per learner")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--data", args->data, "datasets for protocol_s (comma separated)")->delimiter(',')->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->callback([args] {
    nlohmann::json j;
    Rng rng(args->seed);
    // A realistic engine: ideal-data ranges, a pretrained 100-node GNG.
    const host::Dataset ideal = LoadDataset("ideal", host::DatasetOptions{}, args->seed);
    EngineConfig config;
    config.descriptor = ideal.descriptor;
    auto engine = std::make_unique<GngEngine>();
    if (engine->Init(config, args->seed) != Status::kOk) throw std::runtime_error("engine init failed");
    for (int e = 0; e < 50; ++e) {
      for (std::size_t i = 0; i < 300; ++i) (void)engine->Pretrain(ideal.samples[rng.Below(static_cast<std::uint32_t>(ideal.samples.size()))].scaled);
    }
    // descriptor_ns
    {
      beckon::Window w;
      for (std::size_t t = 0; t < kWindowFrames; ++t) w.Push(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F + rng.Uniform01()));
      static DescriptorScratch scratch;
      Descriptor raw;
      const int n = 20000;
      const double t0 = Now();
      for (int i = 0; i < n; ++i) {
        (void)ExtractInstants(w, config.descriptor, scratch, &raw);
        g_sink = g_sink + raw[0];
      }
      j["descriptor_ns"] = (Now() - t0) / n * 1e9;
    }
    // gng_step_ns
    {
      Gng<kMaxNodes> g = engine->model().gng();
      const int n = 200000;
      const double t0 = Now();
      for (int i = 0; i < n; ++i) {
        const Descriptor& xi = ideal.samples[static_cast<std::size_t>(i) % ideal.samples.size()].scaled;
        const Nearest near = g.FindNearest(xi);
        const GngStepResult r = g.Step(xi, near);
        g_sink = g_sink + static_cast<float>(r.removed);
      }
      j["gng_step_ns"] = (Now() - t0) / n * 1e9;
      j["gng_nodes"] = g.size();
    }
    // engine_step_ns: 150 frames, decide, reward
    {
      const int n = 5000;
      Decision d;
      const double t0 = Now();
      for (int i = 0; i < n; ++i) {
        for (std::size_t t = 0; t < kWindowFrames; ++t) (void)engine->PushFrame(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F));
        (void)engine->Decide(&d);
        (void)engine->Reward(static_cast<int>(GoalReward(d, kTableIGoals[static_cast<std::size_t>(i) % 3], 0.1F)));
      }
      j["engine_step_ns"] = (Now() - t0) / n * 1e9;
    }
    // protocol_s per dataset
    nlohmann::json protocol = nlohmann::json::object();
    double first = 0.0;
    for (const std::string& spec : args->data) {
      const host::Dataset data = spec == "ideal" ? ideal : LoadDataset(spec, host::DatasetOptions{}, args->seed);
      host::ExperimentOptions opt;
      opt.runs = args->runs;
      opt.seed = args->seed;
      auto bar = std::make_shared<host::ProgressBar>("protocol " + spec);
      opt.progress = [bar](std::size_t done, std::size_t total) { bar->Update(done, total); };
      const host::ExperimentResult r = host::RunExperiment(data, opt);
      bar->Finish();
      protocol[spec] = r.wall_s;
      if (first == 0.0) first = r.wall_s;
    }
    j["protocol_s"] = first;
    j["protocol_s_by_dataset"] = protocol;
    j["protocol_runs"] = args->runs;
    j["threads"] = std::thread::hardware_concurrency();
    if (args->json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s\n", j.dump(2).c_str());
    }
  });
}

}  // namespace beckon::cli
