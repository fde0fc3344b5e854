#!/usr/bin/env bash
# What happens to the files on --out: paths that are not regular files are refused before
# any work and left as they were; two runs never share one --out; a new run neither
# replaces nor splices a stopped one; a failing write keeps every earlier result and
# checkpoint and still prints the summary. Runs stop by --stop-at, never by timing.
set -u
here=$(cd "$(dirname "$0")" && pwd)
source "$here/support/wait_for_files.sh"
box=$1
source "$here/support/checks.sh"
trap '[[ -n ${holder:-} ]] && kill "$holder" 2>/dev/null; rm -rf "$dir"' EXIT
small=(--lx 20 --ly 20 --n0 0.1 --t-equil 0 --quiet)  # t_end as each case needs

# refused PATTERN ARGS...: one stderr line matching PATTERN, exit status 1 or 2.
refused() {
  local pattern=$1; shift
  "$box" "${small[@]}" "$@" >"$dir/stdout" 2>"$dir/stderr"
  local rc=$?
  if [[ $rc -ne 1 && $rc -ne 2 ]] || [[ $(wc -l <"$dir/stderr") -ne 1 ]] || ! grep -q -- "$pattern" "$dir/stderr"; then
    fail "$* -> rc $rc: $(cat "$dir/stderr")"
    return 1
  fi
  ok "$* -> $(cat "$dir/stderr")"
}

# Paths that are not regular files, refused before any work, left untouched.
mkfifo "$dir/fifo"
refused "is a fifo" --out "$dir/fifo" --overwrite && [[ -p $dir/fifo ]] || fail "the fifo was replaced"
if [[ $(id -u) -eq 0 ]] && mknod "$dir/null" c 1 3 2>/dev/null; then
  refused "is a character device" --out "$dir/null" --overwrite && [[ -c $dir/null ]] || fail "the device node was replaced"
else
  echo "note: not root, the device-node case is covered by the fifo"
fi
mkdir "$dir/folder"
refused "is a directory" --out "$dir/folder" --overwrite && [[ -d $dir/folder ]] || fail "the directory was replaced"
refused "ends in '/'" --out "$dir/new/"
refused "empty value" --out ""
echo text >"$dir/plain"
refused "cannot create the directory" --out "$dir/plain/run.h5"
[[ ! -e $dir/new ]] || fail "a refused run created $dir/new"

# A symbolic link is followed: the result replaces the file it points to, the link stays.
echo old >"$dir/target.h5"
ln -s target.h5 "$dir/link.h5"
if "$box" "${small[@]}" --t-end 1 --out "$dir/link.h5" --overwrite >/dev/null 2>"$dir/stderr" && [[ -L $dir/link.h5 ]] &&
   [[ $(head -c 4 "$dir/target.h5" | od -An -c | tr -d ' ') == '211HDF' ]]; then
  ok "a symbolic link --out: the run replaced its target and kept the link"
else
  fail "symbolic link: $(cat "$dir/stderr")"
fi
echo old >"$dir/target2.h5"
ln -s target2.h5 "$dir/link2.h5"
"$box" "${small[@]}" --t-end 4 --stop-at 2 --overwrite --out "$dir/link2.h5" >/dev/null 2>&1
if [[ -e $dir/target2.h5.checkpoint ]] && "$box" --out "$dir/link2.h5" --resume --quiet >/dev/null 2>"$dir/stderr" &&
   [[ $(head -c 4 "$dir/target2.h5" | od -An -c | tr -d ' ') == '211HDF' && -L $dir/link2.h5 ]]; then
  ok "a stopped run through a symbolic link keeps its files beside the target and resumes through the link"
else
  fail "resume through a symbolic link: $(cat "$dir/stderr")"
fi
ln -s nowhere.h5 "$dir/dangling.h5"
refused "symbolic link to a missing file" --out "$dir/dangling.h5"

# Two runs on one --out: the second is refused while the first holds the files.
"$box" "${small[@]}" --t-end 1e9 --out "$dir/shared.h5" >/dev/null 2>&1 &
holder=$!
wait_for_files $holder "$dir/shared.h5.partial" || fail "the first run ended before it wrote shared.h5.partial"
refused "being written by another run (pid $holder)" --out "$dir/shared.h5" --overwrite
[[ -e $dir/shared.h5.partial ]] || fail "the second run removed the first one's .partial"
kill -TERM "$holder"; wait "$holder"
holder=

# A new run over a stopped one: refused, or (--overwrite) both of its files discarded.
"$box" "${small[@]}" --t-end 4 --out "$dir/stopped.h5" --stop-at 2 >/dev/null 2>&1
if [[ $? -eq 130 && -e $dir/stopped.h5.checkpoint && -e $dir/stopped.h5.partial ]]; then
  ok "--stop-at 2 stopped the run with a checkpoint"
else
  fail "--stop-at did not stop the run"
fi
refused "holds a stopped run" --out "$dir/stopped.h5"
# The same flags on the same --out, so only the run identity tells the two runs apart.
for f in checkpoint checkpoint.output partial; do cp "$dir/stopped.h5.$f" "$dir/saved.$f"; done
"$box" "${small[@]}" --t-end 4 --out "$dir/stopped.h5" --stop-at 2 --overwrite >/dev/null 2>&1
cp "$dir/saved.checkpoint" "$dir/stopped.h5.checkpoint"
refused "belong to different runs" --out "$dir/stopped.h5" --resume
for f in checkpoint.output partial; do cp "$dir/saved.$f" "$dir/stopped.h5.$f"; done
refused "is not after the stopped run's time" --out "$dir/stopped.h5" --resume --t-end 1
if "$box" --out "$dir/stopped.h5" --resume --lx 20.0 --quiet >/dev/null 2>"$dir/stderr"; then
  ok "--resume accepts --lx 20.0 for the stopped run's 20"
else
  fail "--resume --lx 20.0: $(cat "$dir/stderr")"
fi
"$box" "${small[@]}" --t-end 4 --out "$dir/over.h5" --stop-at 2 >/dev/null 2>&1
"$box" "${small[@]}" --t-end 1 --out "$dir/over.h5" --overwrite >/dev/null 2>&1
if [[ -e $dir/over.h5 && ! -e $dir/over.h5.checkpoint && ! -e $dir/over.h5.checkpoint.output &&
      ! -e $dir/over.h5.partial ]]; then
  ok "--overwrite over a stopped run discards its .partial, .checkpoint and .checkpoint.output"
else
  fail "a stopped run's files survived --overwrite"
fi
refused "no checkpoint" --out "$dir/never.h5" --resume

# A write that fails (file size limit: EFBIG, as a full disk gives ENOSPC) keeps the
# earlier result and the last checkpoint, prints the summary and one error line.
echo precious >"$dir/full.h5"
(ulimit -f 200
 exec "$box" --lx 40 --ly 40 --n0 0.1 --t-end 400 --t-equil 0 --rho-every 0.5 --rho-bin 0.5 --checkpoint-every 1e-9 \
   --quiet --overwrite --out "$dir/full.h5") >"$dir/stdout" 2>"$dir/stderr"
rc=$?
if [[ $rc -eq 1 && $(cat "$dir/full.h5") == precious ]] && grep -q "File too large" "$dir/stderr" &&
   [[ $(wc -l <"$dir/stderr") -eq 1 ]] && grep -q "^state digest" "$dir/stdout"; then
  ok "failed write -> rc 1, earlier result kept, summary printed: $(cat "$dir/stderr")"
else
  fail "failed write -> rc $rc, result $(head -c 20 "$dir/full.h5"): $(cat "$dir/stderr")"
fi
if grep -q "checkpoint at t = " "$dir/stderr"; then
  [[ -e $dir/full.h5.checkpoint && -e $dir/full.h5.checkpoint.output && -e $dir/full.h5.partial ]] &&
    ok "the last checkpoint, its copy of the output and the .partial are kept" ||
    fail "the message names a checkpoint that is not there"
else
  [[ -e $dir/full.h5.failed ]] && ok "no checkpoint yet: the output so far is kept as .failed" || fail "nothing kept"
fi

finish
