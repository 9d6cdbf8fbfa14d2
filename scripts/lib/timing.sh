# Stage timing for scripts/setup and scripts/test, and so for .ci/run, which is the two of them.
# Sourced, not run. Every stage appends one line to the file $WAM_TIMING_LOG:
#   name <TAB> start <TAB> end <TAB> cpu <TAB> status
# start and end in seconds since the epoch, cpu the user + system seconds of the processes the
# stage ran (they are all waited for, so the kernel has added them to this shell's children),
# status its exit status. scripts/ci-timing turns the file into the table.

# timing_open: use $WAM_TIMING_LOG if the caller set it (.ci/run does, so that the apt stage of
# scripts/setup and every stage of scripts/test land in one table), else start build/ci-timing.tsv.
timing_open() {
  if [[ -z ${WAM_TIMING_LOG:-} ]]; then
    export WAM_TIMING_LOG="$1/build/ci-timing.tsv"
    mkdir -p "$1/build"
    : >"$WAM_TIMING_LOG"
  fi
}

# User + system seconds of this shell's waited-for children (fields cutime and cstime of
# /proc/PID/stat, in clock ticks), into _timing_cpu_s.
_timing_children_cpu() {
  local stat
  read -r stat <"/proc/$$/stat"
  stat=${stat##*) }  # past "pid (comm) ": field 3 (state) is now the first
  local -a f
  read -ra f <<<"$stat"
  _timing_cpu_s=$(( (f[13] + f[14]) * 1000 / _timing_hz ))  # milliseconds
}
_timing_hz=$(getconf CLK_TCK 2>/dev/null || echo 100)

# timing_stage NAME COMMAND [ARGS...]: runs the command, records it, returns its status.
timing_stage() {
  local name=$1
  shift
  local t0=$EPOCHREALTIME rc=0 c0
  _timing_children_cpu
  c0=$_timing_cpu_s
  "$@" || rc=$?
  _timing_children_cpu
  if [[ -n ${WAM_TIMING_LOG:-} ]]; then
    printf '%s\t%s\t%s\t%d.%03d\t%d\n' "$name" "$t0" "$EPOCHREALTIME" \
      $(( (_timing_cpu_s - c0) / 1000 )) $(( (_timing_cpu_s - c0) % 1000 )) "$rc" >>"$WAM_TIMING_LOG"
  fi
  return "$rc"
}
