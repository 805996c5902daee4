#!/usr/bin/env bash
# Self-test of hil/bench/run-in-bench.sh: status and output come back, arguments are passed
# exactly, the interfaces exist, bad usage is refused, a kernel that dies without a status and
# a hung command both fail (125, 124), and nothing is left behind (work dirs, UML processes).
set -u
cd "$(dirname "$0")/../.."
B=hil/bench/run-in-bench.sh
fails=0
check() {  # check NAME EXPECTED_STATUS ACTUAL_STATUS [OUTPUT PATTERN]
  local name=$1 want=$2 got=$3
  if [ "$want" != "$got" ]; then echo "FAIL $name: status $got, want $want"; fails=$((fails+1)); return; fi
  if [ $# -ge 5 ] && ! grep -q -- "$5" <<<"$4"; then
    echo "FAIL $name: output lacks '$5':"; echo "$4" | tail -20; fails=$((fails+1)); return
  fi
  echo "ok   $name"
}
export WAVECUE_BENCH_DIR=$(mktemp -d "${TMPDIR:-/tmp}/wavecue-selftest.XXXXXX")
trap 'rm -rf "$WAVECUE_BENCH_DIR"' EXIT
# Artifacts (ctest sets WAVECUE_HIL_ARTIFACTS): this script's output in selftest.txt, and the
# bench's own artifacts (candump -L log, bench.json) of the case with CAN traffic in script/.
ART=${WAVECUE_HIL_ARTIFACTS:-}
ART_OPT=()
if [ -n "$ART" ]; then
  mkdir -p "$ART"
  exec > >(tee "$ART/selftest.txt") 2>&1
  ART_OPT=(--artifacts "$ART/script")
fi

# Refused before anything boots.
out=$($B 2>&1); check "no command" 125 $? "$out" "give a BINARY"
out=$($B /etc/passwd 2>&1); check "not executable" 125 $? "$out" "not an executable"
out=$(WAVECUE_BENCH=qemu $B /bin/true 2>&1); check "bad mode" 125 $? "$out" "native, uml or auto"
out=$($B --timeout x /bin/true 2>&1); check "bad timeout" 125 $? "$out" "whole seconds"

# One boot: a binary with awkward arguments; its status and output come back.
out=$($B /bin/bash -c 'echo "args:[$1][$2]"; exit 7' zero 'a b' "it's" 2>&1)
check "binary status and exact arguments" 7 $? "$out" "args:\[a b\]\[it's\]"

# One boot: a script with several processes; the interfaces are there and FD-capable.
out=$($B "${ART_OPT[@]}" --sh 'ip -d link show vcan0 | grep -q "mtu 72" || exit 3
ip -d link show vcan1 | grep -q "mtu 72" || exit 4
ip link show vxcan0 >/dev/null && ip link show vxcan1 >/dev/null || exit 5
candump -n 1 -L vxcan1 > $WAVECUE_BENCH_DIR/dump & sleep 0.5; cansend vxcan0 5A5#0102; wait
cat $WAVECUE_BENCH_DIR/dump; test -d /dev/shm -a -w /dev/shm || exit 6
# The native mode, for real: this UML kernel has CAN, so a nested bench runs natively here.
WAVECUE_BENCH=native hil/bench/run-in-bench.sh --sh "ip -d link show vcan1 | grep -q \"mtu 72\" || exit 8
sleep 100 & exit 9"; echo native-status=$?
pgrep -x sleep >/dev/null && echo native-leftover-process
echo script-done' 2>&1)
st=$?
check "script, interfaces, vxcan pair" 0 $st "$out" "vxcan1 5A5#0102"
check "native mode (nested in UML): status" 0 $st "$out" "native-status=9"
if grep -q native-leftover-process <<<"$out"; then echo "FAIL native mode left a process"; fails=$((fails+1)); fi
if [ -n "$ART" ]; then
  grep -q "5A5#0102" "$ART/script/candump.log" 2>/dev/null && grep -q '"status": 0' "$ART/script/bench.json" \
    && echo "ok   artifacts: candump log and bench.json kept" \
    || { echo "FAIL artifacts: no candump.log with the frame / bench.json in $ART/script"; fails=$((fails+1)); }
fi

# The kernel ends without writing a status: the bench says so and fails.
out=$($B --sh 'halt -f' 2>&1); check "kernel ends without status" 125 $? "$out" "without a status"

# A hung command is killed by the timeout, and its kernel with it.
t0=$(date +%s)
out=$($B --timeout 30 --sh 'sleep 1000' 2>&1); st=$?
check "hung command times out" 124 $st "$out" "TIMEOUT"
[ $(( $(date +%s) - t0 )) -lt 90 ] || { echo "FAIL timeout took too long"; fails=$((fails+1)); }

# Nothing left behind.
left=$(ls -A "$WAVECUE_BENCH_DIR" | grep -v '^dump$' || true)
[ -z "$left" ] && echo "ok   no work directories left" || { echo "FAIL left behind: $left"; fails=$((fails+1)); }
if pgrep -f "init=$WAVECUE_BENCH_DIR/" >/dev/null; then
  echo "FAIL a user-mode-linux process is still running"; fails=$((fails+1))
else
  echo "ok   no user-mode-linux process left"
fi
[ $fails = 0 ] && echo "bench selftest: all passed" || echo "bench selftest: $fails failed"
[ $fails = 0 ]
