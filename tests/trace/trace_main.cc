// Prints the decision trace of the example learning loop with kTraceConfig and then with
// kTraceFewRewardsConfig (2 x 10,000 decisions on noisy streams of the three takes). Built
// twice from this file and learning_loop.cc:
// for the host (beckon_trace_host) and for the board (beckon_trace_target, under QEMU).
// Then the continuous mode (live_loop.cc): spotting decisions are compared too; then the
// statistics descriptor with teach's default learner (statistics_loop.cc).
// tests/trace/compare_traces.cmake checks that both print exactly the same text.
#include <cstddef>

#include "learning_loop.h"
#include "live_loop.h"
#include "statistics_loop.h"

#if BECKON_TRACE_ON_BOARD
#include "beckon/board/board.h"
#else
#include <cstdio>
#endif

namespace {

beckon::GngEngine engine;
beckon::Spotter spotter;

void WriteStdout(void* /*context*/, const char* text, std::size_t length) {
#if BECKON_TRACE_ON_BOARD
  beckon_board_write(1, text, length);
#else
  std::fwrite(text, 1, length, stdout);
#endif
}

}  // namespace

int main() {
  // The paper's learner, then the few-rewards learner (issue 9): both must decide alike.
  const beckon::example::LoopResult paper =
      beckon::example::RunLearningLoop(engine, beckon::example::kTraceConfig, {nullptr, WriteStdout});
  const beckon::example::LoopResult few =
      beckon::example::RunLearningLoop(engine, beckon::example::kTraceFewRewardsConfig, {nullptr, WriteStdout});
  if (!beckon::Ok(paper.status) || !beckon::Ok(few.status)) return 1;
  // The continuous mode too: every spot, rejection, decision and reward, and the digest.
  const beckon::example::LiveResult live =
      beckon::example::RunLiveLoop(engine, spotter, beckon::example::kLiveConfig, {nullptr, WriteStdout});
  if (!beckon::Ok(live.status)) return 1;
  // The statistics descriptor (teach's default) with teach's default learner.
  const beckon::example::LoopResult statistics =
      beckon::example::RunStatisticsLoop(engine, beckon::example::kStatisticsTraceConfig, {nullptr, WriteStdout});
  return beckon::Ok(statistics.status) ? 0 : 1;
}
