#!/usr/bin/env bash
# tools/paper in --quick mode (the paper's boxes to t = 100, a toy sweep): the whole set
# stopped at t = 50 and continued by the same command, every run recorded with how it
# ended, results.csv holding the rows the report needs and made from the records alone,
# a finished set started again running nothing, and --check telling a CSV or a table
# that no longer matches its records. Counts its own checks.
set -u
bin=$1
tools=$(cd "$(dirname "$0")/../tools" && pwd)
source "$(dirname "$0")/support/checks.sh"
paper() { /usr/bin/python3 "$tools/paper.py" --quick --dir "$dir/runs" --report "$dir/report" --bin "$bin" "$@"; }

# The set, stopped at t = 50: every scene run ends stopped there, with a checkpoint.
paper --jobs 2 --stop-at 50 >"$dir/first.txt" 2>&1 || { fail "the set stopped at t = 50"; cat "$dir/first.txt"; }
scenes=$(ls "$dir/report/runs" | grep -v -E '^(fig5|lever|spinodal)' | wc -l)
stopped=$(grep -l '^end: stopped at t = 50$' "$dir/report/runs"/*.txt | wc -l)
[[ $scenes -ge 9 && $stopped -eq $scenes ]] && ok "$stopped of $scenes scene runs recorded as stopped at t = 50" ||
  fail "$stopped of $scenes scene runs recorded as stopped at t = 50"
ls "$dir/runs"/*.h5.checkpoint >/dev/null 2>&1 && ok "checkpoints kept" || fail "no checkpoints after the stop"

# The same command continues: each stopped run resumes and completes.
paper --jobs 2 >"$dir/second.txt" 2>&1 || { fail "the set continued"; cat "$dir/second.txt"; }
resumed=$(grep -c ': resume (' "$dir/second.txt")
[[ $resumed -eq $scenes ]] && ok "$resumed runs resumed from their checkpoints" || fail "$resumed of $scenes runs resumed"
total=$(ls "$dir/report/runs" | wc -l)
completed=$(grep -l '^end: completed$' "$dir/report/runs"/*.txt | wc -l)
[[ $completed -eq $total && $total -ge 11 ]] && ok "all $total runs recorded as completed" ||
  fail "$completed of $total runs recorded as completed"

# A finished set started again runs nothing and leaves the records as they were.
cp -r "$dir/report" "$dir/report-before"
paper --jobs 2 >"$dir/third.txt" 2>&1 || fail "the finished set started again"
if grep -q -E ': (start|resume|restart) \(' "$dir/third.txt"; then fail "a finished run ran again"; else ok "nothing ran again"; fi
diff -r "$dir/report-before/runs" "$dir/report/runs" >/dev/null && ok "records unchanged" || fail "records changed"

# results.csv: the header, and the rows the report needs, each from the records.
/usr/bin/python3 - "$dir/report" <<'PY' && ok "results.csv has the report's rows" || fail "results.csv"
import csv, os, sys
rows = list(csv.reader(open(os.path.join(sys.argv[1], "results.csv"))))
assert rows[0] == ["figure", "engine", "seeds", "quantity", "value", "error"], rows[0]
have = {(r[0], r[1], r[3]): r for r in rows[1:]}
need = [(f, e, q) for f in ("fig3", "fig4") for e in ("ed", "dem")
        for q in ("bubble density", "dense density", "nucleation time", "bubbles at end")]
need += [("dense", "ed", "band low"), ("dense", "ed", "band high"), ("fig5", "ed", "critical q"),
         ("fig5", "ed", "critical n0")]
need += [("spinodal", e, "upper spinodal at q = 0.02") for e in ("ed", "dem")]
missing = [n for n in need if n not in have]
assert not missing, missing
# Two event-driven seeds of each figure ran: their simulated times, read from the records.
assert have[("fig3", "ed", "simulated time")][2:5:2] == ["2", "100"], have[("fig3", "ed", "simulated time")]
PY

# --check: the CSV and the generated tables match the records; a changed value does not.
paper --check >"$dir/check.txt" 2>&1 && ok "$(cat "$dir/check.txt")" || fail "--check on the set it made"
sed -i '2s/,[^,]*,\([^,]*\)$/,123456,\1/' "$dir/report/results.csv"
if paper --check >"$dir/check.txt" 2>&1; then fail "--check passed an altered results.csv"; else ok "altered CSV refused"; fi
paper --record >/dev/null 2>&1
paper --check >/dev/null 2>&1 || fail "--record did not make the CSV again"
sed -i 's/| fig3-ed-seed1 | completed |/| fig3-ed-seed1 | done |/' "$dir/report/paper.md"
if paper --check >"$dir/check.txt" 2>&1; then fail "--check passed an altered table"; else ok "altered table refused"; fi

finish
