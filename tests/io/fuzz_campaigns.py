#!/usr/bin/env python3
"""Fuzzes every example campaign and the seismic file: deterministic mutants (deletions, duplicates,
type swaps, extreme numbers, aliases, encodings, sizes) through `sgf-mc check` (`seismic --check`).
Each must end with exit code 0, 1 or 2, never a signal; a non-zero exit prints one first line starting
"sgf-mc: "; and nothing may be written beside the mutant. Usage: fuzz_campaigns.py SGF_MC EXAMPLES_DIR [N]"""
import os, random, subprocess, sys, tempfile

sgf, examples = sys.argv[1], sys.argv[2]
count = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
rng = random.Random(20261217)
sources = sorted(f for f in os.listdir(examples) if f.endswith(".yaml"))
texts = {f: open(os.path.join(examples, f), encoding="utf-8").read() for f in sources}

EXTREMES = ["0", "-0", "-1", "1e308", "-1e308", "1e-300", "-1e-300", ".nan", ".inf", "-.inf", "nan", "1e400",
            "9223372036854775808", "-9223372036854775809", "0x10", "1_000", "~", "null", "''", "[]", "{}",
            "[1, 2]", "{a: 1}", "yes", "true", "\"3\"", "!!str 5", "&a 1", "*a", "é", "\u202e", "1e-320"]


def lines_of(t):
    return t.split("\n")


def mutate(text):
    ls = lines_of(text)
    kind = rng.randrange(12)
    i = rng.randrange(len(ls))
    if kind == 0:  # delete lines
        del ls[i:i + rng.randint(1, 4)]
    elif kind == 1:  # duplicate a line
        ls.insert(i, ls[i])
    elif kind in (2, 3, 4):  # a value replaced by an extreme or a value of another type
        cand = [k for k, l in enumerate(ls) if ":" in l and not l.lstrip().startswith("#")]
        if cand:
            k = rng.choice(cand)
            head = ls[k].split(":", 1)[0]
            ls[k] = head + ": " + rng.choice(EXTREMES)
    elif kind == 5:  # a list item replaced
        cand = [k for k, l in enumerate(ls) if l.lstrip().startswith("- ")]
        if cand:
            k = rng.choice(cand)
            ls[k] = ls[k][: ls[k].index("-") + 2] + rng.choice(EXTREMES)
    elif kind == 6:  # aliases, self-referencing ones included
        forms = ["a: &x [*x]", "a: &x {b: *x}", "sample: &s {cov: *s}", "x: &y [*y, *y]",
                 "big: &b [1,2,3,4,5,6,7,8,9,10]\nbig2: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nbig3: [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]",
                 "test: *nowhere", "&z schema: 1"]
        ls.insert(i, rng.choice(forms))
    elif kind == 7:  # indentation broken
        ls[i] = " " * rng.randint(1, 5) + ls[i]
    elif kind == 8:  # truncation
        return "\n".join(ls)[: rng.randrange(len(text) + 1)]
    elif kind == 9:  # encodings
        t = "\n".join(ls)
        choice = rng.randrange(5)
        if choice == 0: return "\ufeff" + t
        if choice == 1: return t.replace("\n", "\r\n")
        if choice == 2: return t.encode("utf-16").decode("latin-1")
        if choice == 3: return t[: len(t) // 2] + "\x00" + t[len(t) // 2:]
        return t + "\n\xff\xfe"
    elif kind == 10:  # sizes: a long line, deep nesting, many keys
        choice = rng.randrange(3)
        if choice == 0: ls.insert(i, "x" * 200000 + ": 1")
        elif choice == 1: ls.insert(i, "deep: " + "[" * 5000 + "]" * 5000)
        else: ls.extend(f"k{j}: {j}" for j in range(3000))
    else:  # two mutations
        return mutate(mutate(text))
    return "\n".join(ls)


failures = []
codes = {}
with tempfile.TemporaryDirectory() as tmp:
    for n in range(count):
        src = sources[n % len(sources)]
        mutant = mutate(texts[src])
        work = os.path.join(tmp, f"m{n}")
        os.mkdir(work)
        path = os.path.join(work, src)
        with open(path, "w", encoding="latin-1", errors="replace", newline="") as f:
            f.write(mutant if all(ord(c) < 256 for c in mutant) else mutant.encode("utf-8").decode("latin-1"))
        cmd = [sgf, "seismic", path, "--check"] if src == "seismic.yaml" else [sgf, "check", path]
        try:
            r = subprocess.run(cmd, cwd=work, capture_output=True, timeout=60)
        except subprocess.TimeoutExpired:
            failures.append((n, src, "timeout"))
            continue
        codes[r.returncode] = codes.get(r.returncode, 0) + 1
        err = r.stderr.decode("utf-8", "replace")
        left = sorted(set(os.listdir(work)) - {src})
        problem = None
        if r.returncode not in (0, 1, 2):
            problem = f"exit {r.returncode}"
        elif r.returncode != 0 and not err.startswith("sgf-mc: "):
            problem = "first line: " + err[:120].replace("\n", "|")
        elif left:
            problem = "wrote " + ", ".join(left)
        if problem:
            failures.append((n, src, problem))
        if problem and len(failures) <= 5:
            sys.stderr.write(f"mutant {n} of {src}: {problem}\n--- mutant head ---\n{mutant[:400]}\n")

print(f"{count} mutants of {len(sources)} files: exit codes {dict(sorted(codes.items()))}, {len(failures)} failures")
sys.exit(1 if failures else 0)
