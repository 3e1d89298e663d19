// The example's continuous mode (see live_loop.h).
#include "live_loop.h"

#include "text_line.h"

namespace beckon::example {
namespace {

constexpr std::uint32_t kHalf = static_cast<std::uint32_t>(kWindowFrames / 2U);
constexpr std::uint32_t kMatchFrames = 90;  // algorithm.md §3, spotting: within 3 s (30 Hz) after the tag

// Static: 3.2 KiB of descriptors are too much for a firmware stack. The windows they are
// described from are the engine's own (PushFrame, DescribeUnscaled): no second window or scratch.
Descriptor tag_raw[kLiveTagCount];
Descriptor tag_xi[kLiveTagCount];
float tag_d_sq[kLiveTagCount];


// The raw descriptor of the window centred on tag t, through the engine's window: the
// kWindowFrames pushes replace all it held. An untracked frame (all zero) or one out of range
// is an error here, not a gap: a tag window is a training window, and the recording has none.
Status TagDescriptor(GngEngine& engine, std::size_t t, Descriptor* raw) {
  const std::uint32_t first = TagWindowStart(t);
  for (std::uint32_t k = 0; k < kWindowFrames; ++k) BECKON_TRY(engine.PushFrame(LiveFrame(first + k).hand));
  return engine.DescribeUnscaled(raw);
}

// The tag a spot's window belongs to: the one nearest its centre inside [due - 149, due], if
// the decision comes within kMatchFrames after it. kLiveTagCount if none.
std::size_t TagOf(std::uint32_t centre, std::uint32_t due, std::uint32_t offset) {
  std::size_t best = kLiveTagCount;
  std::uint32_t best_gap = 0;
  for (std::size_t t = 0; t < kLiveTagCount; ++t) {
    const std::uint32_t f = kLiveTags[t].frame + offset;
    if (f + kWindowFrames <= due || f > due || due - f > kMatchFrames) continue;
    const std::uint32_t gap = f > centre ? f - centre : centre - f;
    if (best == kLiveTagCount || gap < best_gap) {
      best = t;
      best_gap = gap;
    }
  }
  return best;
}

}  // namespace

std::uint32_t TagWindowStart(std::size_t t) {
  const std::uint32_t c = kLiveTags[t].frame;
  std::uint32_t first = c > kHalf ? c - kHalf : 0U;
  if (first + kWindowFrames > kLiveFrames) first = static_cast<std::uint32_t>(kLiveFrames - kWindowFrames);
  return first;
}

SpotterFrame LiveFrame(std::size_t i) {
  const float* f = kLiveStream[i];
  SpotterFrame s;
  s.hand = Vec3(f[0], f[1], f[2]);
  s.hip_centre = Vec3(f[3], f[4], f[5]);
  s.shoulder_centre = Vec3(f[6], f[7], f[8]);
  return s;
}

LiveResult RunLiveLoop(GngEngine& engine, Spotter& spotter, const LiveLoopConfig& config, const LineSink& sink) {
  LiveResult result;
  auto fail = [&](Status s) {
    result.status = s;
    return result;
  };
  // Scaling ranges from the tag windows, as the harness computes them from a dataset. The
  // windows are described by the engine, which needs an Init first and takes the ranges only
  // at Init: so it is initialised twice, first with the default ranges (DescribeUnscaled does
  // not read them), then with the tag windows' own (Init resets everything the first left).
  EngineConfig engine_config;
  Status s = engine.Init(engine_config, config.engine_seed);
  if (!Ok(s)) return fail(s);
  ScalingAccumulator acc;
  for (std::size_t t = 0; t < kLiveTagCount; ++t) {
    s = TagDescriptor(engine, t, &tag_raw[t]);
    if (!Ok(s)) return fail(s);
    acc.Add(tag_raw[t]);
  }
  s = acc.Ranges(Scaling::kPooled, &engine_config.descriptor.ranges);
  if (Ok(s)) s = engine.Init(engine_config, config.engine_seed);
  if (Ok(s)) s = spotter.Init(SpotterConfig{});
  if (!Ok(s)) return fail(s);
  // The pretraining windows are aligned the way the spotter aligns them (a calibration pass:
  // each tag's window is the one of the spot that matches it; the tag-centred one if none),
  // since a spot's window is centred on the movement's peak, not on the tag, and the
  // descriptor's frame fields see the difference.
  for (std::size_t k = 0; k < kLiveFrames; ++k) {
    Spot spot;
    bool due = false;
    s = PushLive(engine, spotter, LiveFrame(k), &spot, &due);
    if (s == Status::kUntrackedFrame || s == Status::kInputOutOfRange) continue;
    if (!Ok(s)) return fail(s);
    const std::size_t tag = due ? TagOf(spot.centre, spot.due, 0U) : kLiveTagCount;
    if (tag == kLiveTagCount) continue;
    s = engine.DescribeUnscaled(&tag_raw[tag]);
    if (!Ok(s)) return fail(s);
  }
  for (std::size_t t = 0; t < kLiveTagCount; ++t) tag_xi[t] = ScaleDescriptor(tag_raw[t], engine_config.descriptor);
  // Pretraining inputs: a tag window's raw fields times (1 + u), u ~ U[-0.05, 0.05], as the
  // ideal dataset is made (algorithm.md §1), so that nodes do not sit on the 20 windows themselves
  // and the rejection threshold measures a spread, not zero.
  Rng rng(config.stream_seed);
  for (std::uint32_t i = 0; i < config.pretrain_inputs; ++i) {
    const Descriptor raw = NoisyCopy(tag_raw[rng.Below(static_cast<std::uint32_t>(kLiveTagCount))], 0.05F, rng);
    s = engine.Pretrain(ScaleDescriptor(raw, engine_config.descriptor));
    if (!Ok(s)) return fail(s);
  }
  for (std::size_t t = 0; t < kLiveTagCount; ++t) {
    const float d = NearestDistanceSq(engine.model(), tag_xi[t]);
    tag_d_sq[t] = d < 0.0F ? 0.0F : d;
  }
  float threshold = 0.0F;
  s = RejectionThreshold(tag_d_sq, kLiveTagCount, 1.0F, 1.0F, &threshold);
  if (!Ok(s)) return fail(s);
  {
    TextLine line;
    line.Text("live: pretrained nodes=").Unsigned(static_cast<std::uint32_t>(engine.model().size()));
    line.Text(" threshold=").Fixed3(threshold).Text(" bits=").Hex(FloatBits(threshold));
    Emit(sink, line);
  }

  for (std::uint32_t pass = 0; pass < config.passes; ++pass) {
    spotter.Reset();
    result.tags += static_cast<std::uint32_t>(kLiveTagCount);
    bool used[kLiveTagCount] = {};
    for (std::size_t k = 0; k < kLiveFrames; ++k) {
      Spot spot;
      bool due = false;
      s = PushLive(engine, spotter, LiveFrame(k), &spot, &due);
      if (s == Status::kUntrackedFrame || s == Status::kInputOutOfRange) continue;  // skipped, like a sensor gap
      if (!Ok(s)) return fail(s);
      if (!due) continue;
      // The spotter counts from 0 each pass and every frame of this recording is accepted, so
      // spotter frame numbers are recording frame numbers.
      ++result.spotted;
      Descriptor xi;
      s = engine.Describe(&xi);
      if (!Ok(s)) return fail(s);
      const float d_sq = NearestDistanceSq(engine.model(), xi);
      const bool unknown = IsUnknown(engine.model(), xi, threshold);
      const std::size_t tag = TagOf(spot.centre, spot.due, 0U);
      const bool match = tag < kLiveTagCount && !used[tag];
      if (match) {
        used[tag] = true;
        ++result.matched;
      }
      TextLine line;
      line.Text("spot pass=").Unsigned(pass).Text(" first=").Unsigned(spot.first).Text(" centre=").Unsigned(spot.centre);
      line.Text(" due=").Unsigned(spot.due).Text(" d2bits=").Hex(FloatBits(d_sq));
      line.Text(" tag=").Text(match ? "yes" : "no");
      if (unknown) {
        line.Text(" unknown");
        Emit(sink, line);
        continue;
      }
      Decision d;
      s = engine.DecideOn(xi, &d);
      if (!Ok(s)) return fail(s);
      ++result.accepted;
      line.Text(" node=").Unsigned(d.node);
      line.Text(" bits=").Hex(FloatBits(d.action.x)).Text(",").Hex(FloatBits(d.action.y)).Text(",").Hex(FloatBits(d.action.theta));
      if (tag < kLiveTagCount) {
        const Reward r = GoalReward(d, kTableIGoals[static_cast<std::size_t>(kLiveTags[tag].gesture)],
                                    engine.config().learner.step_len);
        s = engine.Reward(r);
        if (!Ok(s)) return fail(s);
        ++result.rewards[static_cast<int>(r) + 1];
        line.Text(" reward=").Signed(static_cast<int>(r));
      }
      Emit(sink, line);
    }
  }
  result.digest = EngineDigest(engine);
  TextLine line;
  line.Text("live: tags=").Unsigned(result.tags).Text(" spotted=").Unsigned(result.spotted);
  line.Text(" matched=").Unsigned(result.matched).Text(" accepted=").Unsigned(result.accepted);
  line.Text(" rewards=").Unsigned(result.rewards[0]).Text(",").Unsigned(result.rewards[1]).Text(",").Unsigned(result.rewards[2]);
  line.Text(" digest=").Hex(result.digest);
  Emit(sink, line);
  return result;
}

}  // namespace beckon::example
