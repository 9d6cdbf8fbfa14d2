#!/bin/sh
# wam-ctrl's bus tools over a real SocketCAN interface: wam-sim --can serves the virtual WAM and
# wam-ctrl probe, get and set talk to it as two processes, as on a real bus: the probe (GETs
# only: the pucks stay asleep), get, set with its read-back, waking a puck, a write that could
# move the arm refused (and its MODE unchanged), the same write forced and refused by the WAM
# (its safety module is not ACTIVE), an unknown property, a node that does not answer, an
# interface that does not exist. Every exit status is checked, every output printed.
# POSIX sh: it runs in the VM's busybox as well as on a host with vcan.
#   bus_tools_vcan.sh WAM_SIM WAM_CTRL [WORK_DIR]
# Environment: WAM_VCAN_IFACE (default vcan0); WAM_BUS_TOOLS_TIMEOUT_MS, the tools' reply
# window (default 500: a VM under TCG answers in milliseconds, not the 50 ms default's
# microseconds).
set -u
sim="$1"
ctrl="$2"
work="${3:-/tmp/wam-bus-tools}"
iface="${WAM_VCAN_IFACE:-vcan0}"
to="${WAM_BUS_TOOLS_TIMEOUT_MS:-500}"
rm -rf "$work"
mkdir -p "$work"
fail=0
say() { echo "bus_tools_vcan: $*"; }
bad() { echo "bus_tools_vcan: FAIL: $*"; fail=1; }
# expect STATUS NAME COMMAND...: runs it, prints its output, checks its exit status.
expect() {
  want="$1"
  name="$2"
  exe="$3"
  shift 3
  "$exe" "$@" >"$work/$name.out" 2>"$work/$name.err"
  got=$?
  echo "---- $name: wam-ctrl $* (exit $got)"
  cat "$work/$name.out" "$work/$name.err"
  [ "$got" -eq "$want" ] || bad "$name: exit $got, expected $want"
}
# has NAME TEXT: the fixed string TEXT is in NAME's output or errors.
has() { grep -qF -- "$2" "$work/$1.out" "$work/$1.err" || bad "$1: no '$2' in its output"; }

"$sim" --can "$iface" --time lockstep --wait 120 --out "$work/sim" >"$work/sim.out" 2>&1 &
sim_pid=$!
i=0
while ! grep -q "serving the WAM" "$work/sim.out" 2>/dev/null && [ $i -lt 60 ]; do sleep 1; i=$((i + 1)); done
[ $i -lt 60 ] || bad "wam-sim --can did not start serving within 60 s"

expect 0 probe "$ctrl" probe --can "$iface" --timeout-ms "$to"
has probe "6 nodes answered GET STAT within $to ms (GETs only)"
for row in "   1  motor           200  0 monitor" "   8  force-torque      1  0 monitor" \
  "  10  safety          200  2 ready    1 idle     safety VERS >= 61  VL1 7372  VL2 8192  TL1 7372  TL2 8191  ZERO 1"; do
  has probe "$row"
done
expect 0 probe_json "$ctrl" probe --can "$iface" --timeout-ms "$to" --json
has probe_json '"sets_sent": 0'
has probe_json '"node": 10, "role": "safety", "role_value": 2, "vers": 200, "stat": 2'

expect 0 get_vl2 "$ctrl" get safety vl2 --can "$iface" --timeout-ms "$to"
has get_vl2 "node 10 (safety, VERS 200, STAT 2 ready): VL2 = 8192"
expect 0 set_vl1 "$ctrl" set 10 VL1 6000 --can "$iface" --timeout-ms "$to"
has set_vl1 "SET VL1 = 6000 (id 45); reads back 6000"
expect 0 get_vl1 "$ctrl" get 10 VL1 --can "$iface" --timeout-ms "$to" --json
has get_vl1 '"property": "VL1", "id": 45, "value": 6000'

# Puck 1 in monitor mode has no MODE; woken (allowed: a woken puck is IDLE) it has.
expect 5 mode_asleep "$ctrl" get 1 MODE --can "$iface" --timeout-ms "$to"
has mode_asleep "node 1 (motor, VERS 200, STAT 0 monitor) has no property 'MODE' in its table (monitor mode)"
expect 0 wake "$ctrl" set 1 STAT 2 --can "$iface" --timeout-ms "$to"
has wake "reads back 2 (ready)"
expect 7 refused "$ctrl" set 1 MODE 2 --can "$iface" --timeout-ms "$to"
has refused "refused: SET MODE = 2 to node 1 (motor, VERS 200, STAT 2 ready) could move the arm"
has refused "wam-ctrl set 1 MODE 2 --force"
expect 0 mode_after "$ctrl" get 1 MODE --can "$iface" --timeout-ms "$to"
has mode_after "MODE = 0 (idle)"
# Forced, it goes out; the WAM takes TORQUE only from the pendant's Activate: not taken.
expect 1 forced "$ctrl" set 1 MODE 2 --force --can "$iface" --timeout-ms "$to"
has forced "did not take SET MODE = 2: it reads back 0 (idle)"

expect 0 probe_awake "$ctrl" probe --can "$iface" --timeout-ms "$to"
has probe_awake "   1  motor           200  2 ready    0 idle     motor VERS >= 175  CTS 4096  IPNM 2700  PIDX 1  GRPA 0  GRPB 1  GRPC 4"
has probe_awake "VL1 6000"

expect 5 unknown "$ctrl" get 10 FOO --can "$iface" --timeout-ms "$to"
has unknown "node 10 (safety, VERS 200, STAT 2 ready) has no property 'FOO'"
expect 4 silent "$ctrl" get 7 STAT --can "$iface" --timeout-ms "$to"
has silent "node 7 did not answer GET STAT on $iface within $to ms"
expect 3 no_iface "$ctrl" probe --can nosuch0
expect 6 bad_value "$ctrl" set 10 VL1 0x1FFFFFFFF --can "$iface"

# The tools never drive the arm, so wam-sim's end by --masters never comes: SIGTERM ends its run
# (cleanly: exit 0), and its summary shows what the WAM saw: no torque frame, one MODE = TORQUE
# refused (the forced write), nothing malformed.
kill -TERM $sim_pid
i=0
while kill -0 $sim_pid 2>/dev/null && [ $i -lt 60 ]; do sleep 1; i=$((i + 1)); done
wait $sim_pid
src=$?
cat "$work/sim.out"
[ $src -eq 0 ] || bad "wam-sim --can exit $src, expected 0"
sum="$work/sim/summary.json"
grep -q '"torque_frames": 0,' "$sum" || bad "wam-sim saw torque frames: $(grep -o '"torque_frames": [0-9]*' "$sum")"
grep -q '"torque_refused": 1}' "$sum" || bad "wam-sim did not refuse exactly one MODE = TORQUE: $(grep -o '"torque_refused": [0-9]*' "$sum")"
grep -q '"malformed": 0,' "$sum" || bad "wam-sim counted malformed frames"
[ $fail -eq 0 ] && say "all checks passed: probe, get, set, a refused and a forced move, every error, over $iface"
exit $fail
