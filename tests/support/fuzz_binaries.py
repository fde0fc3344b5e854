"""Random command lines for every shaker binary, run with --check.

    fuzz_binaries.py BIN_DIR WORK_DIR SEED COMMANDS [PROGRAM...]

For each program (default: all of them) the flags are read from its --help, and
COMMANDS command lines are drawn with SEED (a stream of its own per program): one to four of its flags (and sometimes its
presets, a --config file of random keys, --resume), each with a value drawn from numbers
at the edges (0, negative, 1e-300, 1e300, 2^64, NaN, infinities, empty, text) and
ordinary ones. Each runs with --check, so that an accepted command is checked as for
its work but runs none. What must hold, whatever the command:
  - exit 0 with one "<program>: checked:" line on stdout; or
  - exit 1 (a refusal) or 2 (a command line that does not parse) with exactly one
    "<program>: error: " line on stderr;
  - nothing else: no crash or other status, no second line, no hang (300 s), and no file
    in --out's place.
Prints each failure and a count; exits 1 on any failure.
"""
import os
import random
import re
import subprocess
import sys

PROGRAMS = ["shaker-box", "shaker-bubble", "shaker-coarsening", "shaker-dense-nucleation", "shaker-tilted",
            "shaker-eos", "shaker-normal-form", "shaker-normal-form-diagram", "shaker-phases"]
# What every command already gives, and flags that only print and exit.
FIXED = {"--out", "--check", "--help", "-h", "--version"}
VALUES = ["0", "-1", "1", "2", "0.02", "0.5", "3.7", "17", "100", "1e-300", "1e300", "-1e300", "nan", "inf", "-inf",
          "", "abc", "1e9", "18446744073709551616", "-0", "0x10", "1,2", "2 3", "4000"]


def flags_of(bin_dir, program):
    text = subprocess.run([os.path.join(bin_dir, program), "--help"], capture_output=True, text=True).stdout
    flags = []
    for line in text.splitlines():
        for flag in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", line.split("  ")[1] if line.startswith("  ") and
                               len(line.split("  ")) > 1 else line):
            if flag not in FIXED and flag not in flags:
                flags.append(flag)
    return flags


def presets_of(bin_dir, program):
    text = subprocess.run([os.path.join(bin_dir, program), "--help"], capture_output=True, text=True).stdout
    found = re.findall(r"\b(fast|paper)\b", text)
    return sorted(set(found))


def command(rng, bin_dir, program, flags, presets, work, run_file, k):
    args = [os.path.join(bin_dir, program)]
    if program == "shaker-phases":
        args.append(rng.choice([run_file, run_file, os.path.join(work, "missing.h5"), "/dev/null", work]))
    if presets and rng.random() < 0.3:
        args += ["--preset", rng.choice(presets + ["nope"])]
    for _ in range(rng.randint(1, 4)):
        flag = rng.choice(flags)
        if flag in ("--resume", "--overwrite", "--quiet", "--adapt-skin", "--no-adapt-skin") and rng.random() < 0.8:
            args.append(flag)
        elif flag == "--config":
            path = os.path.join(work, f"config-{k}.ini")
            with open(path, "w") as f:
                for _ in range(rng.randint(0, 3)):
                    key = rng.choice(flags).lstrip("-")
                    f.write(f"{key} = {rng.choice(VALUES)}\n")
            args += [flag, path]
        else:
            args.append(flag)
            for _ in range(rng.choice([1, 1, 1, 2, 0])):
                args.append(rng.choice(VALUES))
    out = os.path.join(work, f"out-{k}.h5")
    return args + ["--check", "--out", out], out


def main():
    bin_dir, work, seed, count = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    programs = sys.argv[5:] or PROGRAMS
    run_file = os.path.join(work, "run.h5")
    failures = checks = accepted = 0
    for program in programs:
        # Each program its own stream: its command lines do not depend on which others run.
        rng = random.Random(f"{seed}:{program}")
        flags, presets = flags_of(bin_dir, program), presets_of(bin_dir, program)
        if not flags:
            print(f"FAIL: {program}: no flags read from --help")
            failures += 1
            continue
        for k in range(count):
            args, out = command(rng, bin_dir, program, flags, presets, work, run_file, k)
            checks += 1
            shown = " ".join(repr(a) if (" " in a or a == "") else a for a in args[1:])
            try:
                r = subprocess.run(args, capture_output=True, text=True, timeout=300, errors="replace")
            except subprocess.TimeoutExpired:
                print(f"FAIL: {program} {shown}: no answer within 300 s")
                failures += 1
                continue
            errors = r.stderr.splitlines()
            if r.returncode == 0:
                ok = any(line.startswith(f"{program}: checked:") for line in r.stdout.splitlines())
                accepted += ok
            elif r.returncode in (1, 2):
                ok = len(errors) == 1 and errors[0].startswith(f"{program}: error: ")
            else:
                ok = False
            if os.path.exists(out):
                ok = False
                os.remove(out)
            if not ok:
                failures += 1
                print(f"FAIL: {program} {shown}: exit {r.returncode}, stderr: {r.stderr[:400]!r}, "
                      f"stdout: {r.stdout[:200]!r}")
    print(f"{checks - failures} of {checks} command lines passed ({accepted} accepted by --check), {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
