#!/usr/bin/python3
"""Compares two snapshots of tools/behaviour_snapshot.sh value for value.

    tools/behaviour_compare.py OLD_DIR NEW_DIR

JSON files are compared as trees: every key and every value equal (numbers exactly, bit for
bit), except the keys that hold a measurement of the machine rather than a result (wall time,
the time of writing, paths of the snapshot's own folder). CSV and text files are compared line
by line after the same folder names are replaced. HTML and images are not compared (they embed
the JSON and CSV that are). Exits 0 when the snapshots agree, 1 with a list of differences.
"""
import json
import math
import os
import re
import sys

# Keys whose values measure the machine or the moment, not the computation.
VOLATILE_KEYS = re.compile(r"(wall|elapsed|cpu)_?time|_wall_s$|^wall_s$|^seconds$|created|written_at|"
                           r"timestamp|^date$|^generated$|duration_wall|runs_per_s|threads$|^host")
SKIP_SUFFIXES = (".html", ".png", ".svg", ".sqlite", ".lock")
VOLATILE_LINE = re.compile(r'"(wall_time_s|generated)"')
TIMING_LINE = re.compile(r"(\d+(\.\d+)?) ?(s|ms|MB)\b|\.tmp-\d+|\[\d+/\d+\]")


def norm_text(s, old, new):
    for d in sorted((old, new), key=len, reverse=True):  # the longer first: one may start the other
        s = s.replace(d, "<SNAP>")
    return s


def compare_json(a, b, path, out, dirs):
    if isinstance(a, str) and isinstance(b, str):
        a, b = norm_text(a, *dirs), norm_text(b, *dirs)
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if VOLATILE_KEYS.search(k):
                continue
            if k not in a or k not in b:
                out.append(f"{path}.{k}: only in {'new' if k not in a else 'old'}")
                continue
            compare_json(a[k], b[k], f"{path}.{k}", out, dirs)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items, now {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            compare_json(x, y, f"{path}[{i}]", out, dirs)
    elif isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return
    elif a != b or type(a) is not type(b):
        out.append(f"{path}: {a!r} -> {b!r}")


def files(root):
    for d, _, names in os.walk(root):
        for n in names:
            p = os.path.join(d, n)
            yield os.path.relpath(p, root)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    old, new = (os.path.abspath(p) for p in sys.argv[1:])
    a, b = set(files(old)), set(files(new))
    diffs = []
    for rel in sorted(a ^ b):
        if not rel.endswith(SKIP_SUFFIXES):
            diffs.append(f"{rel}: only in {'old' if rel in a else 'new'}")
    compared = 0
    for rel in sorted(a & b):
        if rel.endswith(SKIP_SUFFIXES):
            continue
        pa, pb = os.path.join(old, rel), os.path.join(new, rel)
        compared += 1
        if rel.endswith(".json"):
            with open(pa) as fa, open(pb) as fb:
                try:
                    ja, jb = json.load(fa), json.load(fb)
                except json.JSONDecodeError as e:
                    diffs.append(f"{rel}: not JSON ({e})")
                    continue
            out = []
            compare_json(ja, jb, rel, out, (old, new))
            diffs += out[:20] + ([f"{rel}: ... {len(out) - 20} more"] if len(out) > 20 else [])
            continue
        with open(pa, errors="replace") as fa, open(pb, errors="replace") as fb:
            la = norm_text(fa.read(), old, new).splitlines()
            lb = norm_text(fb.read(), old, new).splitlines()
        if rel.endswith(".log") or rel.endswith(".txt"):
            # messages carry timings ("0.3 s", "0.11 MB", the summary's wall time), and parallel
            # work prints in the order it ends: compared as sorted lines with those masked
            def mask(lines):
                return sorted(TIMING_LINE.sub("<T>", x) for x in lines if not VOLATILE_LINE.search(x))
            la, lb = mask(la), mask(lb)
        if la != lb:
            n = sum(1 for x, y in zip(la, lb) if x != y) + abs(len(la) - len(lb))
            first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
            diffs.append(f"{rel}: {n} lines differ, first at line {first + 1}: "
                         f"{la[first] if first < len(la) else '<end>'!r} -> "
                         f"{lb[first] if first < len(lb) else '<end>'!r}")
    print(f"behaviour_compare: {compared} files compared, {len(diffs)} differences")
    for d in diffs:
        print("  " + d)
    return 0 if not diffs else 1


if __name__ == "__main__":
    sys.exit(main())
