// Example firmware for the mps2_an386 board: learns what the three recorded gestures mean.
//
// One engine in a static; the learning loop (learning_loop.cc, shared with the host trace
// program) pretrains the GNG on the ideal dataset of the compiled-in takes, then streams the
// takes frame by frame, decides, and lets the goal teacher reward each decision until every
// gesture earned reward 0, and verifies one more round. One line per decision on stdout;
// stack and run time on stderr. Exit 0 when all three were learned and verified, 1 if not
// within kDemoConfig.max_steps, 2 on an engine error.
#include <cstddef>
#include <cstdint>

#include "beckon/board/board.h"
#include "learning_loop.h"
#include "text_line.h"

namespace {

beckon::GngEngine engine;

void WriteStdout(void* /*context*/, const char* text, std::size_t length) { beckon_board_write(1, text, length); }

void Report(beckon::example::TextLine& line) {
  std::size_t length = 0;
  const char* text = line.Finish(&length);
  beckon_board_write(2, text, length);
}

}  // namespace

int main() {
  const std::uint64_t start = beckon_board_ticks();
  const beckon::example::LoopResult result =
      beckon::example::RunLearningLoop(engine, beckon::example::kDemoConfig, {nullptr, WriteStdout});
  const std::uint64_t ticks = beckon_board_ticks() - start;

  beckon::example::TextLine line;
  line.Text("firmware: stack high-water ").Unsigned(beckon_board_stack_high_water());
  line.Text(" of ").Unsigned(beckon_board_stack_size()).Text(" bytes, engine ").Unsigned(sizeof engine);
  line.Text(" bytes, ").Unsigned(ticks).Text(" ticks at ").Unsigned(BECKON_BOARD_CPU_HZ).Text(" Hz");
  Report(line);

  if (!beckon::Ok(result.status)) return 2;
  return result.all_learned && result.verified ? 0 : 1;
}
