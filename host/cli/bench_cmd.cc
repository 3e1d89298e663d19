// beckon bench: timing figures of the core and of the whole protocol, as JSON.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "beckon/engine.h"
#include "experiments/experiment.h"
#include "commands.h"
#include "options.h"

namespace beckon::cli {
namespace {

// CPU time of this thread: on a shared machine it leaves out the time other processes had the
// core (wall time does not).
double ThreadCpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

// Defeats dead-code elimination of benchmarked results.
volatile float g_sink = 0.0F;

// Median of `rounds` timings of f() in thread CPU time, each in ns per call of `calls` calls.
template <class F>
double MedianNs(int rounds, int calls, F&& f) {
  std::vector<double> ns;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = ThreadCpu();
    for (int i = 0; i < calls; ++i) f(i);
    ns.push_back((ThreadCpu() - t0) / calls * 1e9);
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

const char* LanesIsa(std::size_t lanes) {
  switch (lanes) {
    case 16: return "avx512f";
    case 8: return "avx2";
    case 4: return "sse2";
    default: return "scalar";
  }
}

}  // namespace

void AddBench(CLI::App& app) {
  struct Args {
    bool json = false;
    int runs = 100;
    std::vector<std::string> data{"ideal"};
    std::vector<std::string> only{"gng", "descriptor", "engine", "protocol"};
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Timing figures (median of 5 rounds each, in thread CPU time; protocol_s in wall time):\n"
      "descriptor_ns (one 150-frame window),\n"
      "gng_step_ns and gng_steps_per_s (nearest + step at 100 nodes, 20-D; gng_nearest_ns the search\n"
      "alone), engine_step_ns (push 150 frames, decide, reward) and protocol_s (the full protocol,\n"
      "100 runs x six learners, per dataset). The JSON names the CPU and the vector width of the\n"
      "nearest-node kernel. Release builds only give meaningful numbers.\n\n"
      "Example:  beckon bench --json\n"
      "          beckon bench --json --only gng\n"
      "          beckon bench --json --only protocol --data ideal,../shared/data/msrc12");
  cmd->add_flag("--json", args->json, "print one JSON object instead of text");
  cmd->add_option("--only", args->only, "figures to measure (comma separated)")
      ->delimiter(',')
      ->check(CLI::IsMember({"gng", "descriptor", "engine", "protocol"}))
      ->capture_default_str();
  cmd->add_option("--runs", args->runs, "protocol runs per learner")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--data", args->data, "datasets for protocol_s, comma separated: each one dataset (experiment's and teach's --data a,b is one dataset from several folders)")->delimiter(',')->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed")->capture_default_str();
  cmd->callback([args] {
    auto want = [&](const char* name) { return std::find(args->only.begin(), args->only.end(), name) != args->only.end(); };
    nlohmann::json j;
    j["cpu"] = CpuModel();
    j["timer"] = "thread CPU time (protocol_s: wall time)";
    j["threads"] = std::thread::hardware_concurrency();
    j["gng_vector_lanes"] = gng::NearestLanes();
    j["gng_vector_isa"] = LanesIsa(gng::NearestLanes());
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
    if (want("descriptor")) {
      beckon::Window w;
      for (std::size_t t = 0; t < kWindowFrames; ++t) w.Push(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F + rng.Uniform01()));
      static DescriptorScratch scratch;
      Descriptor raw;
      j["descriptor_ns"] = MedianNs(5, 4000, [&](int) {
        (void)ExtractInstants(w, config.descriptor, scratch, &raw);
        g_sink = g_sink + raw[0];
      });
    }
    if (want("gng")) {
      const auto& samples = ideal.samples;
      auto xi = [&](int i) -> const Descriptor& { return samples[static_cast<std::size_t>(i) % samples.size()].scaled; };
      Gng<kMaxNodes> g = engine->model().gng();
      const double nearest_ns = MedianNs(5, 100000, [&](int i) { g_sink = g_sink + g.FindNearest(xi(i)).d1_sq; });
      const double step_ns = MedianNs(5, 100000, [&](int i) {
        const Nearest near = g.FindNearest(xi(i));
        g_sink = g_sink + static_cast<float>(g.Step(xi(i), near).removed);
      });
      j["gng_nearest_ns"] = nearest_ns;
      j["gng_step_ns"] = step_ns;
      j["gng_steps_per_s"] = 1e9 / step_ns;
      j["gng_nodes"] = g.size();
      j["gng_edges"] = g.edge_count();
    }
    if (want("engine")) {  // 150 frames, decide, reward
      Decision d;
      j["engine_step_ns"] = MedianNs(5, 1000, [&](int i) {
        for (std::size_t t = 0; t < kWindowFrames; ++t) (void)engine->PushFrame(Vec3(rng.Uniform01(), rng.Uniform01(), 2.0F));
        (void)engine->Decide(&d);
        (void)engine->Reward(GoalReward(d, kTableIGoals[static_cast<std::size_t>(i) % 3], 0.1F));
      });
    }
    if (want("protocol")) {
      nlohmann::json protocol = nlohmann::json::object();
      nlohmann::json protocol_cpu = nlohmann::json::object();  // all threads: ~ wall time x cores when idle
      double total = 0.0;
      for (const std::string& spec : args->data) {
        const host::Dataset data = spec == "ideal" ? ideal : LoadDataset(spec, host::DatasetOptions{}, args->seed);
        host::ExperimentOptions opt;
        opt.runs = args->runs;
        opt.seed = args->seed;
        auto bar = std::make_shared<host::ProgressBar>("protocol " + spec);
        opt.progress = [bar](std::size_t done, std::size_t n) { bar->Update(done, n); };
        const std::clock_t cpu0 = std::clock();
        const host::ExperimentResult r = host::RunExperiment(data, opt);
        protocol_cpu[spec] = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
        bar->Finish();
        protocol[spec] = r.wall_s;
        if (total == 0.0) j["protocol_s"] = r.wall_s;
        total += r.wall_s;
      }
      j["protocol_s_by_dataset"] = protocol;
      j["protocol_cpu_s_by_dataset"] = protocol_cpu;
      j["protocol_s_total"] = total;
      j["protocol_runs"] = args->runs;
    }
    if (args->json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s\n", j.dump(2).c_str());
    }
  });
}

}  // namespace beckon::cli
