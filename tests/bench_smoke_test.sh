#!/usr/bin/env bash
# The benchmark pipeline end to end at toy sizes: every benchmark writes a JSON report with
# the machine description and positive figures, the effect benchmark reaches the program
# built without effect code, and tools/plot_bench.py turns the reports into the report.
# The figures themselves are the benchmarks' business (tools/bench), not this test's.
set -euo pipefail
bin=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
common=(--t-relax 20 --repeat 1 --cache "$dir/cache")
"$bin/shaker-bench-throughput" --n 1536 3072 --threads 1 2 --particle-steps 1e6 "${common[@]}" \
  --json "$dir/throughput.json" >/dev/null
"$bin/shaker-bench-throughput" --n 1536 --n0 0.05 0.3 --threads 1 --particle-steps 1e6 "${common[@]}" \
  --json "$dir/density.json" >/dev/null
"$bin/shaker-bench-ed" --n 1536 --n0 0.05 0.3 --collisions 2e4 --t-relax 20 --repeat 1 \
  --json "$dir/ed_density.json" >/dev/null
"$bin/shaker-bench-ed" --n 1536 --collisions 2e4 --t-relax 20 --repeat 1 --schedule calendar heap \
  --json "$dir/ed.json" >/dev/null
# The programs' own figures, at the short spans of --quick.
/usr/bin/python3 "$src/tools/bench_scenes.py" "$bin" "$dir/scenes.json" --quick >/dev/null
# A setting of the paper-cost table: matched contacts at a long step and a wide skin.
"$bin/shaker-bench-throughput" --n 1536 --threads 1 --contact-law matched --tc 0.08 --steps-per-contact 5 \
  --skin 1 --particle-steps 1e6 "${common[@]}" --json "$dir/cost-matched-0.08-5.json" >/dev/null
if "$bin/shaker-bench-throughput" --contact-law soft >"$dir/err" 2>&1; then
  echo "FAIL: an unknown contact model was accepted" >&2; exit 1
fi
grep -q "soft" "$dir/err" || { echo "FAIL: the error does not name the model: $(cat "$dir/err")" >&2; exit 1; }
# The peer comparison checks its contact settings before it looks for LAMMPS.
if "$bin/shaker-bench-peer" --tc 0 --steps-per-contact 50 >"$dir/err" 2>&1; then
  echo "FAIL: shaker-bench-peer accepted t_c = 0" >&2; exit 1
fi
grep -q -- "--tc" "$dir/err" || { echo "FAIL: the error does not name --tc: $(cat "$dir/err")" >&2; exit 1; }
"$bin/shaker-bench-effects" --n 1536 --particle-steps 3e6 "${common[@]}" --json "$dir/effects.json" >/dev/null
"$bin/shaker-bench-neighbors" --n 1536 --n0 0.15 --skin 0.2 0.4 --particle-steps 1e6 "${common[@]}" \
  --json "$dir/neighbors.json" >/dev/null
if "$bin/shaker-bench-neighbors" --skin -1 >"$dir/err" 2>&1; then
  echo "FAIL: a negative skin was accepted" >&2; exit 1
fi
grep -q "skin -1" "$dir/err" || { echo "FAIL: the error does not name the skin: $(cat "$dir/err")" >&2; exit 1; }

/usr/bin/python3 - "$dir" <<'PY'
import json, os, sys
d = sys.argv[1]
expect = {"throughput": "particle_steps_per_s", "density": "particle_steps_per_s", "ed_density": "collisions_per_s",
          "ed": "collisions_per_s", "cost-matched-0.08-5": "particle_steps_per_s",
          "effects": "particle_steps_per_s", "neighbors": "particle_steps_per_s"}
for name, key in expect.items():
    rep = json.load(open(os.path.join(d, name + ".json")))
    assert rep["machine"]["cpu"] and rep["machine"]["commit"], name
    assert rep["results"] and all(r[key] > 0 for r in rep["results"]), name
scenes = [r["scene"] for r in json.load(open(os.path.join(d, "effects.json")))["results"]]
assert scenes[0].startswith("bare") and "without effect code" in scenes[-1], scenes
assert len({(r["n"], r["threads"]) for r in json.load(open(os.path.join(d, "throughput.json")))["results"]}) == 4
adapted = [r for r in json.load(open(os.path.join(d, "neighbors.json")))["results"] if r["adapted"]]
assert len(adapted) == 2 and all(r["skin"] > 0 for r in adapted), adapted  # one per builder
ed = json.load(open(os.path.join(d, "ed.json")))["results"]
assert sorted(r["schedule"] for r in ed) == ["calendar", "heap"], ed
assert [r for r in ed if r["schedule"] == "calendar"][0]["calendar_over_heap"] > 0, ed
sc = json.load(open(os.path.join(d, "scenes.json")))["results"]
assert sc["paper_box_ed_seconds_per_time_unit"] > 0 and len(sc["box_15360_two_threads_over_one"]) == 1, sc
assert all(sc["paper_box_dem_1pct_per_core_over_ed"][k] > 0 for k in ("1", "2")), sc
cost = json.load(open(os.path.join(d, "cost-matched-0.08-5.json")))["parameters"]
assert cost["contact_law"] == "matched" and cost["tc"] == 0.08 and cost["skin"] == 1, cost
PY
/usr/bin/python3 "$src/tools/plot_bench.py" "$dir" >/dev/null
for section in "The speed targets" "What the paper's runs cost" "DEM throughput" "Cost against density" "Effect costs" \
  "Neighbor lists"; do
  grep -q "$section" "$dir/report.md" || { echo "FAIL: report.md lacks '$section'" >&2; exit 1; }
done
for row in "on an indexed binary heap" "DEM at its 1% setting, 2 thread" "shaker-box N = 15360 from a fresh start"; do
  grep -q "$row" "$dir/report.md" || { echo "FAIL: the targets lack the row '$row'" >&2; exit 1; }
done
for png in scaling density effects neighbors; do
  [[ -s "$dir/$png.png" ]] || { echo "FAIL: no $png.png" >&2; exit 1; }
done
echo "bench pipeline: all reports and plots written"
