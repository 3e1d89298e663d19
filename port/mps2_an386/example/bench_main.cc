// Per-gesture cost on the target: instructions of one full decide + reward cycle and of the
// descriptor alone, on a 100-node GNG (pretrained as in the example), Large neighbourhood.
//
// Run under QEMU with -icount shift=0: its virtual clock then advances 1 ns per instruction,
// and SysTick (the processor clock, BECKON_BOARD_CPU_HZ) turns that into ticks. The bench
// calibrates ticks per instruction with a loop of known length, so it does not rely on the
// clock rate. Without -icount the numbers are host-time noise (the ctest always sets it).
//
// Exit 0; 1 if the mean cycle exceeds BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS (when > 0); 2 on an
// engine error.
#include <cstddef>
#include <cstdint>

#include "beckon/board/board.h"
#include "learning_loop.h"
#include "live_loop.h"
#include "text_line.h"

#ifndef BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS
#define BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS 0
#endif

namespace {

using beckon::example::TextLine;

beckon::GngEngine engine;
beckon::Spotter spotter;
#if BECKON_WITH_STATISTICS
beckon::GngEngine stats_engine;  // the teaching image's: the statistics descriptor's window
#endif
volatile float sink;  // keeps the separately measured descriptor live

constexpr std::uint32_t kCycles = 300;  // 100 per gesture
constexpr std::uint32_t kCalibrationIterations = 1000000;  // 2 instructions each

void Print(TextLine& line) {
  std::size_t length = 0;
  const char* text = line.Finish(&length);
  beckon_board_write(1, text, length);
}

struct Stat {
  std::uint64_t sum = 0;
  std::uint64_t max = 0;
  void Add(std::uint64_t v) {
    sum += v;
    if (v > max) max = v;
  }
};

// Instructions per 1000 ticks, measured (QEMU: 40000 at 25 MHz).
std::uint64_t InstructionsPerKiloTick() {
  std::uint32_t n = kCalibrationIterations;
  const std::uint64_t t0 = beckon_board_ticks();
  __asm__ volatile(
      ".syntax unified\n"  // Thumb-1 inline asm defaults to divided syntax
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+l"(n)
      :
      : "cc");
  const std::uint64_t ticks = beckon_board_ticks() - t0;
  return ticks == 0U ? 0U : 2000ULL * kCalibrationIterations / ticks;
}

void PrintStat(const char* name, const Stat& s, std::uint64_t per_kilo_tick) {
  TextLine line;
  line.Text("bench: ").Text(name).Text(" mean ").Unsigned(s.sum * per_kilo_tick / kCycles / 1000U);
  line.Text(" max ").Unsigned(s.max * per_kilo_tick / 1000U).Text(" instructions");
  Print(line);
}


// What the live benches feed: the recording as it is, or with the person spotter's second hand
// (the recording carries the right hand only; the left is its mirror image through the body's
// sagittal plane, x about the hip centre: a plausible hand whose cost is what matters here) and,
// for the statistics descriptor's body window, shoulders 0.18 m either side of the centre.
enum class Hands { kRecorded, kMirrored, kMirroredWithShoulders };

struct LiveStat {
  Stat frame;                ///< PushLive's instructions per frame
  std::uint32_t frames = 0;  ///< frames PushLive took
  std::uint32_t dues = 0;    ///< spots due
};

// One PushLive per frame of the compiled-in recording, into `spotter`; `on_due(spot)` runs for
// each spot due (outside the measured interval).
template <typename OnDue>
LiveStat BenchLive(beckon::GngEngine& e, Hands hands, std::uint64_t overhead, OnDue on_due) {
  using namespace beckon;
  LiveStat stat;
  for (std::size_t k = 0; k < example::kLiveFrames; ++k) {
    SpotterFrame f = example::LiveFrame(k);
    if (hands != Hands::kRecorded) {
      f.hand_right = f.hand;
      f.hand_left = Vec3(2.0F * f.hip_centre[0] - f.hand[0], f.hand[1], f.hand[2]);
    }
    if (hands == Hands::kMirroredWithShoulders) {
      f.shoulder_left = f.shoulder_centre - Vec3(0.18F, 0.0F, 0.0F);
      f.shoulder_right = f.shoulder_centre + Vec3(0.18F, 0.0F, 0.0F);
    }
    Spot spot;
    bool due = false;
    const std::uint64_t a = beckon_board_ticks();
    const Status s = PushLive(e, spotter, f, &spot, &due);
    const std::uint64_t b = beckon_board_ticks();
    if (!Ok(s)) continue;
    stat.frame.Add(b - a - overhead);
    ++stat.frames;
    if (!due) continue;
    ++stat.dues;
    on_due(spot);
  }
  return stat;
}

// "bench: push one live frame (<what>) mean M max X instructions over N frames[, D spots due]",
// and with a `json` name the JSON line the size report reads.
void PrintLive(const char* what, const char* json, const LiveStat& s, std::uint64_t per_kilo_tick) {
  const std::uint64_t mean = s.frames == 0U ? 0U : s.frame.sum * per_kilo_tick / s.frames / 1000U;
  TextLine line;
  line.Text("bench: push one live frame (").Text(what).Text(") mean ").Unsigned(mean);
  line.Text(" max ").Unsigned(s.frame.max * per_kilo_tick / 1000U).Text(" instructions over ").Unsigned(s.frames);
  line.Text(" frames");
  if (json != nullptr) line.Text(", ").Unsigned(s.dues).Text(" spots due");
  Print(line);
  if (json == nullptr) return;
  TextLine j;
  j.Text("{\"bench\":\"").Text(json).Text("\",\"instructions_mean\":").Unsigned(mean);
  j.Text(",\"instructions_max\":").Unsigned(s.frame.max * per_kilo_tick / 1000U).Text("}");
  Print(j);
}

}  // namespace

int main() {
  using namespace beckon;
  const std::uint64_t per_kilo_tick = InstructionsPerKiloTick();
  // The cost of reading the clock itself, taken off every interval.
  const std::uint64_t r0 = beckon_board_ticks();
  const std::uint64_t overhead = beckon_board_ticks() - r0;

  Rng rng(example::kTraceConfig.stream_seed);
  Descriptor raw[example::kTakeCount];
  if (!Ok(engine.Init(example::ExampleEngineConfig(), example::kTraceConfig.engine_seed))) return 2;
  if (!Ok(example::TakeDescriptors(engine, raw))) return 2;
  if (!Ok(example::PretrainIdeal(engine, raw, example::kTraceConfig.pretrain_inputs, rng))) return 2;

  Stat push, decide, reward, cycle, descriptor;
  for (std::uint32_t i = 0; i < kCycles; ++i) {
    const std::size_t t = i % example::kTakeCount;
    const std::uint64_t a = beckon_board_ticks();
    if (!Ok(example::FeedTake(engine, t, example::kTraceConfig.frame_noise_m, rng))) return 2;
    const std::uint64_t b = beckon_board_ticks();
    Descriptor scaled;
    if (!Ok(engine.Describe(&scaled))) return 2;  // what Decide computes first, measured alone
    const std::uint64_t c = beckon_board_ticks();
    Decision d;
    if (!Ok(engine.Decide(&d))) return 2;
    const std::uint64_t e = beckon_board_ticks();
    const Reward r = GoalReward(d, kTableIGoals[static_cast<std::size_t>(example::kTakes[t].gesture)],
                                engine.config().learner.step_len);
    if (!Ok(engine.Reward(r))) return 2;
    const std::uint64_t f = beckon_board_ticks();
    sink = scaled[0];
    push.Add(b - a - overhead);
    descriptor.Add(c - b - overhead);
    decide.Add(e - c - overhead);
    reward.Add(f - e - overhead);
    cycle.Add(f - c - 2U * overhead);
  }

  TextLine head;
  head.Text("bench: ").Unsigned(kCycles).Text(" cycles, ").Unsigned(engine.model().size());
  head.Text(" GNG nodes, ").Unsigned(per_kilo_tick).Text(" instructions per 1000 ticks");
  Print(head);
  PrintStat("push 150 frames      ", push, per_kilo_tick);
  PrintStat("descriptor           ", descriptor, per_kilo_tick);
  PrintStat("decide               ", decide, per_kilo_tick);
  PrintStat("reward               ", reward, per_kilo_tick);
  PrintStat("decide+reward cycle  ", cycle, per_kilo_tick);

  const std::uint64_t mean_cycle = cycle.sum * per_kilo_tick / kCycles / 1000U;
  TextLine json;
  json.Text("{\"bench\":\"cycle\",\"instructions_mean\":").Unsigned(mean_cycle);
  json.Text(",\"instructions_max\":").Unsigned(cycle.max * per_kilo_tick / 1000U);
  json.Text(",\"descriptor_mean\":").Unsigned(descriptor.sum * per_kilo_tick / kCycles / 1000U);
  json.Text(",\"push150_mean\":").Unsigned(push.sum * per_kilo_tick / kCycles / 1000U).Text("}");
  Print(json);
  // Continuous mode: one PushLive per frame of the compiled-in recording (spotter + the
  // engine's window), excluding the decision on a due spot. Measured over the whole stream.
  if (!Ok(spotter.Init(SpotterConfig{}))) return 2;
  const LiveStat plain = BenchLive(engine, Hands::kRecorded, overhead, [](const Spot&) {});
  PrintLive("spotter + window", "live_frame", plain, per_kilo_tick);
#if BECKON_WITH_FOLLOW
  // The person spotter (SpotMode::kFollow): both hands.
  SpotterConfig follow_config;
  follow_config.mode = SpotMode::kFollow;
  if (!Ok(spotter.Init(follow_config))) return 2;
  const LiveStat follow = BenchLive(engine, Hands::kMirrored, overhead, [](const Spot&) {});
  PrintLive("follow spotter, both hands + window", "live_frame_follow", follow, per_kilo_tick);
#if BECKON_WITH_STATISTICS
  // The teaching image's continuous mode: the follow spotter feeding the statistics
  // descriptor's body window, and the segment descriptor (Engine::DescribeLast) at each spot.
  EngineConfig stats_config = example::ExampleEngineConfig();
  stats_config.descriptor.kind = DescriptorKind::kStatistics;
  for (float& scale : stats_config.descriptor.features.scale) scale = 1.0F;
  if (!Ok(stats_engine.Init(stats_config, 1U)) || !Ok(spotter.Init(follow_config))) return 2;
  Stat segment;
  std::uint32_t segments = 0;
  const LiveStat body = BenchLive(stats_engine, Hands::kMirroredWithShoulders, overhead, [&](const Spot& spot) {
    Descriptor xi;
    const std::uint64_t c = beckon_board_ticks();
    const Status d = stats_engine.DescribeLast(SpotFrames(spot), &xi);
    const std::uint64_t e = beckon_board_ticks();
    if (!Ok(d)) return;
    sink = xi[0];
    segment.Add(e - c - overhead);
    ++segments;
  });
  PrintLive("follow spotter + body window", nullptr, body, per_kilo_tick);
  TextLine sd;
  sd.Text("bench: segment descriptor (statistics, DescribeLast) mean ");
  sd.Unsigned(segments == 0U ? 0U : segment.sum * per_kilo_tick / segments / 1000U);
  sd.Text(" max ").Unsigned(segment.max * per_kilo_tick / 1000U).Text(" instructions over ").Unsigned(segments).Text(" spots");
  Print(sd);
#endif
#endif
  if (BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS > 0 && mean_cycle > BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS) {
    TextLine over;
    over.Text("bench: OVER the goal of ").Unsigned(BECKON_BENCH_MAX_CYCLE_INSTRUCTIONS).Text(" instructions per cycle");
    Print(over);
    return 1;
  }
  return 0;
}
