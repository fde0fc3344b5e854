# Sourced by the command-line tests. refuse PATTERN ARGS...: "$program" ARGS --out
# "$dir/refused.h5" must fail with exactly one line on stderr that matches PATTERN, and
# leave no result. Needs $program and $dir; counts a check in $passed.
refuse() {
  local pattern=$1; shift
  if "$program" "$@" --out "$dir/refused.h5" 2>"$dir/err"; then echo "FAIL: accepted $*"; exit 1; fi
  [[ $(wc -l <"$dir/err") -eq 1 ]] && grep -q -- "$pattern" "$dir/err" && [[ ! -e $dir/refused.h5 ]] ||
    { echo "FAIL: $* ->"; cat "$dir/err"; exit 1; }
  echo "ok: $(cat "$dir/err")"
  passed=$((${passed:-0} + 1))
}
