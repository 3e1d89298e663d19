#pragma once
// The example's continuous mode, platform-neutral like learning_loop.h (the firmware and the
// host trace program compile it and must print identical lines):
//
//   scaling ranges and GNG pretraining from the tag-centred windows of the compiled-in
//   continuous recording (live_stream.h) -> rejection threshold from their nearest-node
//   distances -> the whole recording frame by frame through PushLive; every due spot is
//   described, rejected as unknown or decided, the goal teacher rewards an accepted spot by
//   the tag in its window -> one line per spot, then a summary scored as algorithm.md §3 (spotting) scores it.

#include <cstddef>
#include <cstdint>

#include "beckon/engine.h"
#include "beckon/spotter.h"
#include "learning_loop.h"
#include "live_stream.h"

namespace beckon::example {

struct LiveLoopConfig {
  std::uint64_t engine_seed;
  std::uint64_t stream_seed;      ///< pretraining order
  std::uint32_t pretrain_inputs;  ///< GNG pretraining inputs drawn from the tag windows
  std::uint32_t passes;           ///< times the recording is streamed (learning goes on)
};
inline constexpr LiveLoopConfig kLiveConfig = {3U, 4U, 6000U, 3U};

struct LiveResult {
  Status status = Status::kOk;
  std::uint32_t spotted = 0, matched = 0, accepted = 0, tags = 0;  ///< over all passes
  std::uint32_t rewards[3] = {};  ///< count of -1, 0, +1
  std::uint32_t digest = 0;       ///< EngineDigest at the end
};

LiveResult RunLiveLoop(GngEngine& engine, Spotter& spotter, const LiveLoopConfig& config, const LineSink& sink);

/// First frame of the window centred on tag t, shifted inward at the recording's ends.
std::uint32_t TagWindowStart(std::size_t t);

/// Frame i of the recording as the spotter takes it.
SpotterFrame LiveFrame(std::size_t i);

}  // namespace beckon::example
