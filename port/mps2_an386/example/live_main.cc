// Example firmware, continuous mode: spots the gestures in a compiled-in 112 s recording
// (live_stream.h), rejects what is far from every node, decides and learns on the target.
//
// One engine and one spotter in statics; live_loop.cc (shared with the host trace program)
// pretrains on the recording's tag windows, then streams it frame by frame. One line per spot
// on stdout; stack and run time on stderr. Exit 0 when recall and precision against the
// recording's tags are both >= 0.8 and some spots were accepted and rewarded, 1 if not, 2 on
// an engine error.
#include <cstddef>
#include <cstdint>

#include "beckon/board/board.h"
#include "live_loop.h"
#include "text_line.h"

namespace {

beckon::GngEngine engine;
beckon::Spotter spotter;

void WriteStdout(void* /*context*/, const char* text, std::size_t length) { beckon_board_write(1, text, length); }

}  // namespace

int main() {
  const std::uint64_t start = beckon_board_ticks();
  const beckon::example::LiveResult r =
      beckon::example::RunLiveLoop(engine, spotter, beckon::example::kLiveConfig, {nullptr, WriteStdout});
  const std::uint64_t ticks = beckon_board_ticks() - start;

  beckon::example::TextLine line;
  line.Text("firmware: stack high-water ").Unsigned(beckon_board_stack_high_water());
  line.Text(" of ").Unsigned(beckon_board_stack_size()).Text(" bytes, engine ").Unsigned(sizeof engine);
  line.Text(" + spotter ").Unsigned(sizeof spotter).Text(" bytes, ").Unsigned(ticks).Text(" ticks");
  std::size_t length = 0;
  const char* text = line.Finish(&length);
  beckon_board_write(2, text, length);

  if (!beckon::Ok(r.status)) return 2;
  const bool recall = 10U * r.matched >= 8U * r.tags;
  const bool precision = 10U * r.matched >= 8U * r.spotted;
  const bool learned = r.accepted > 0U && r.rewards[0] + r.rewards[1] + r.rewards[2] > 0U;
  return recall && precision && learned ? 0 : 1;
}
