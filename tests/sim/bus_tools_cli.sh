#!/usr/bin/env bash
# wam-ctrl's bus tools as an executable: the help texts, every usage and value error, an
# interface that cannot be opened, and, over an SLCAN line (a UNIX socket) to wam-sim, probe,
# get, an unknown property, a refused write and a node that does not answer — each with its exit
# status (wam-ctrl probe --help lists them). wam-sim --slcan listen: takes one master, so each
# command gets its own wam-sim.
#   bus_tools_cli.sh WAM_SIM WAM_CTRL WORK_DIR
set -u
sim="$1"
ctrl="$2"
w="$3"
rm -rf "$w" && mkdir -p "$w"
fail=0
bad() { echo "bus_tools_cli: FAIL: $*"; fail=1; }
# expect STATUS NAME -- COMMAND...: the exit status, the output in $w/NAME.out and NAME.err.
expect() {
  local want="$1" name="$2"
  shift 3
  "$@" >"$w/$name.out" 2>"$w/$name.err"
  local got=$?
  if [[ $got -ne $want ]]; then
    bad "$name: exit $got, expected $want"
    cat "$w/$name.out" "$w/$name.err"
  else
    echo "ok: $name (exit $got)"
  fi
}
# has NAME TEXT: TEXT (a fixed string) is in NAME's output or errors.
has() { grep -qF -- "$2" "$w/$1.out" "$w/$1.err" || { bad "$1: no '$2' in:"; cat "$w/$1.out" "$w/$1.err"; }; }

expect 0 help -- "$ctrl" --help
has help "wam-ctrl probe"
has help "wam-ctrl set NODE PROP VALUE"
for t in probe get set; do
  expect 0 "$t-help" -- "$ctrl" "$t" --help
  has "$t-help" "Usage: wam-ctrl $t"
  has "$t-help" "7 refused: the write could move the arm"
done
has set-help "motor: MODE T"

expect 2 no-bus -- "$ctrl" probe
has no-bus "probe needs --can IFACE or --slcan SPEC"
expect 2 unknown-flag -- "$ctrl" probe --can vcan0 --frobnicate
has unknown-flag "unknown option '--frobnicate'"
expect 2 missing-prop -- "$ctrl" get 1 --can vcan0
expect 2 extra-arg -- "$ctrl" get 1 STAT 2 --can vcan0
expect 2 bad-node -- "$ctrl" get 99 STAT --can vcan0
has bad-node "bad NODE '99'"
expect 2 force-with-get -- "$ctrl" get 1 MODE --force --can vcan0
expect 2 bad-timeout -- "$ctrl" probe --can vcan0 --timeout-ms 0
expect 6 bad-value -- "$ctrl" set 10 VL1 lots --can vcan0
has bad-value "bad VALUE 'lots'"
expect 6 value-beyond-32-bits -- "$ctrl" set 10 VL1 4294967296 --can vcan0
# This kernel has no CAN (a kernel with vcan has no nosuchcan0): exit 3 either way.
expect 3 no-interface -- "$ctrl" probe --can nosuchcan0
expect 3 no-slcan-peer -- "$ctrl" get 10 VL2 --slcan "unix:$w/absent.sock"
has no-slcan-peer "absent.sock"

# session NAME STATUS ARGS...: wam-ctrl ARGS --slcan to a fresh wam-sim, which is then stopped
# (SIGTERM: a clean end, exit 0; the tools never drive the arm, so no --masters count ends it).
# wam-sim builds its WAM only once the master has connected (a tenth of a second or more on a
# loaded machine): the first reply window must be longer than that.
session() {
  local name="$1" want="$2"
  shift 2
  local sock="$w/$name.sock"
  "$sim" --slcan "listen:$sock" --time lockstep --wait 30 --out "$w/$name-sim" >"$w/$name-sim.out" 2>&1 &
  local pid=$! i=0
  while [[ ! -S $sock ]] && [[ $i -lt 300 ]]; do sleep 0.1; i=$((i + 1)); done
  [[ -S $sock ]] || bad "$name: wam-sim did not create $sock"
  # wam-sim builds its WAM only once the tool has connected, which under ASan on a loaded
  # machine took more than 1.5 s (CI): a 10 s window, which costs only probe (it waits the
  # window out for the absent ids) and the silent node.
  expect "$want" "$name" -- "$ctrl" "$@" --slcan "unix:$sock" --timeout-ms 10000
  # It takes SIGTERM as the end of a run once it serves (its handler is set by then).
  i=0
  while ! grep -q "serving the WAM" "$w/$name-sim.out" && [[ $i -lt 300 ]]; do sleep 0.1; i=$((i + 1)); done
  kill -TERM $pid 2>/dev/null
  wait $pid
  local src=$?
  [[ $src -eq 0 ]] || { bad "$name: wam-sim exit $src"; cat "$w/$name-sim.out"; }
}
session probe 0 probe
cat "$w/probe.out"
has probe "6 nodes answered GET STAT within 10000 ms (GETs only)"
has probe "  10  safety          200  2 ready    1 idle     safety VERS >= 61  VL1 7372  VL2 8192  TL1 7372  TL2 8191  ZERO 1"
session probe-json 0 probe --json
python3 -m json.tool "$w/probe-json.out" >/dev/null || bad "probe --json is not JSON: $(cat "$w/probe-json.out")"
has probe-json '"sets_sent": 0'
session get 0 get safety tl2
has get "node 10 (safety, VERS 200, STAT 2 ready): TL2 = 8191"
session unknown 5 get 1 MODE
has unknown "node 1 (motor, VERS 200, STAT 0 monitor) has no property 'MODE' in its table (monitor mode)"
session refused 7 set safety MODE 2
has refused "refused: SET MODE = 2 to node 10"
has refused "--force"
session silent 4 get 7 STAT
has silent "node 7 did not answer GET STAT"
[[ $fail -eq 0 ]] && echo "bus_tools_cli: every exit status as documented"
exit $fail
