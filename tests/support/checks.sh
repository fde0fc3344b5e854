# shellcheck shell=bash
# Sourced by the shell tests: a scratch folder, $dir, removed at exit, and the tally of the
# checks. ok MESSAGE and fail MESSAGE count a check passed or failed and go on, so that one
# run reports every failure; finish prints the tally and is the test's exit status. A test
# that has more to clean up at exit sets its own trap, which must remove "$dir" too.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
passed=0 failures=0
ok() { echo "ok: $*"; passed=$((passed + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
finish() {
  echo "$passed passed, $failures failed"
  [[ $failures -eq 0 ]]
}
