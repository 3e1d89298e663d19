#!/usr/bin/env bash
# `beckon teach --tty` in a detached tmux session: send keys, read the pane, check that the
# pose and the status change.   tty_test.sh <path to beckon>
set -u
beckon="${1:?usage: tty_test.sh <path to beckon>}"
socket="beckon-tty-test-$$"          # a private tmux server: never touches anyone else's sessions
session="teach"
work="$(mktemp -d "${TMPDIR:-/tmp}/beckon-tty-test.XXXXXX")"
model="$work/model.bkmi"
tm() { tmux -L "$socket" "$@"; }
cleanup() {
  tm kill-server 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

fail() {
  echo "FAIL: $*"
  echo "---- pane ----"
  tm capture-pane -p -t "$session" 2>/dev/null
  echo "--------------"
  exit 1
}
pane() { tm capture-pane -p -t "$session"; }
# wait_for REGEX [seconds]: until the pane matches.
wait_for() {
  local pattern="$1" limit="${2:-30}" i
  for ((i = 0; i < limit * 10; i++)); do
    if pane | grep -Eq -- "$pattern"; then return 0; fi
    sleep 0.1
  done
  fail "the pane never showed /$pattern/ within ${limit}s"
}
# press KEY REGEX...: send the key, then wait for each REGEX in turn.
press() {
  tm send-keys -t "$session" "$1"
  shift
  local pattern
  for pattern in "$@"; do wait_for "$pattern"; done
}
# step KEY WHAT REGEX...: press, then "ok   WHAT".
step() {
  local key="$1" what="$2"
  shift 2
  press "$key" "$@"
  echo "ok   $what"
}
turtle_line() { pane | grep -Eo 'turtle   x +[-0-9.]+   y +[-0-9.]+   theta +[-0-9.]+ deg' | head -1; }
# turtle_moved VAR FROM UNMOVED WHAT: VAR := the turtle's line, which must differ from FROM (else
# fail: UNMOVED); then "ok   WHAT: <the line>".
turtle_moved() {
  local now
  now="$(turtle_line)"
  [[ "$now" != "$2" ]] || fail "$3"
  printf -v "$1" '%s' "$now"
  echo "ok   $4: $now"
}

tm -f /dev/null new-session -d -s "$session" -x 150 -y 45 \
  "'$beckon' teach --tty --data ideal --seed 1 --model '$model'; echo \"exit status \$?\"; sleep 30" ||
  fail "cannot start tmux"

wait_for 'keys     1 2 3 perform' 180
wait_for 'turtle   x   5\.544   y   5\.544   theta    0\.0 deg'
start="$(turtle_line)"
echo "ok   the terminal view starts at the spawn pose: $start"

press 1 'last     #1 come closer \(you\)' 'pending  yes'
turtle_moved moved "$start" "the pose did not change after performing come closer" \
  "key 1 performs come closer and the turtle moves"
step g "key g rewards good" 'rewards  good 1  bad 0  done 0' 'history  \+1 \(newest last\)'

press 1 'last     #2 come closer'
turtle_moved further "$moved" "the second performance did not go further" "the next performance shows what was learned"
step d "key d trains the node (the table says yes)" 'rewards  good 1  bad 0  done 1' '^.*1 come closer .* yes *$'

press 2 'last     #3 go away'
step b "key 2 performs go away, b rewards bad" 'rewards  good 1  bad 1  done 1'

wait_for 'u undo - a auto - s save - q quit'
step u "key u takes the bad back (the keys line names it)" \
  '> took back bad for node [0-9]+: reward it again' 'rewards  good 1  bad 0  done 1' 'pending  yes'

# Any width: at 120 and at 70 columns every line is whole (folded, not cut).
for cols in 120 70; do
  tm resize-window -t "$session" -x "$cols" -y 60
  wait_for 'q quit' 10
  wait_for 'u undo' 10
  if [[ "$cols" -ge 80 ]]; then wait_for 'gesture +node +action \(x, y\) +Q +good +bad +done +trained' 10; fi
  pane | grep -q 'trained' || fail "the word trained is gone at $cols columns"
  too_long="$(pane | awk -v w="$cols" 'length($0) > w' | wc -l)"
  [[ "$too_long" == 0 ]] || fail "$too_long line(s) wider than $cols columns"
  pane | grep -q 'traine$' && fail "a word is cut at $cols columns"
  echo "ok   at $cols columns nothing is cut (no line wider than the terminal; the keys line whole)"
done
tm resize-window -t "$session" -x 150 -y 45

press a 'auto     ON' 'auto     ON .*, [1-9][0-9]* episodes'
step a "key a toggles the automatic teacher, which performs by itself" 'auto     off'

press s '> saved [0-9]+ bytes to '
[[ -s "$model" ]] || fail "s did not write $model"
echo "ok   key s saves the model"

press q 'exit status 0'
pane | grep -q 'beckon teach: saved the model to' || fail "quitting did not save the model"
echo "ok   key q quits cleanly and saves"
echo "tty_test: all passed"
