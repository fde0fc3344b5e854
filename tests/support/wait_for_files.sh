# shellcheck shell=bash
# Sourced by the tests that stop a run once it is under way. wait_for_files PID PATH...:
# returns 0 once every PATH exists, or 1 once process PID has ended first. It waits on the
# files and the process, never for a fixed time, so a slow machine only makes it longer.
wait_for_files() {
  local pid=$1 path missing
  shift
  while kill -0 "$pid" 2>/dev/null; do
    missing=0
    for path in "$@"; do [[ -e $path ]] || missing=1; done
    ((missing)) || return 0
    sleep 0.05
  done
  return 1
}
