# shellcheck shell=bash
# Sourced by the tests that stop a run once it is under way. wait_for_files PID PATH...:
# returns 0 once every PATH exists, or 1 once process PID has ended without them. It waits
# on the files and the process, never for a fixed time, so a slow machine only makes it
# longer; and the files are looked at once more after the process has ended, so that a
# fast one that writes them and ends between two looks is not taken for one that did not.
wait_for_files() {
  local pid=$1
  shift
  while kill -0 "$pid" 2>/dev/null; do
    files_exist "$@" && return 0
    sleep 0.05
  done
  files_exist "$@"
}

# files_exist PATH...: whether every PATH exists.
files_exist() {
  local path
  for path in "$@"; do [[ -e $path ]] || return 1; done
}
