#!/usr/bin/env python3
"""check_tidy.py: clang-tidy (.clang-tidy) over every C++ translation unit of the tree.

A full run takes about 12 minutes on a 2-core machine, so a translation unit is skipped when its
exact inputs were already checked clean: tools/tidy_verified.txt lists, per translation unit, a
SHA-256 of everything clang-tidy sees of the project (the unit, every project and generated header
it includes from the build's dependency log, its compile command with the tree's paths
normalised, .clang-tidy and the clang-tidy version). A unit whose inputs changed in any way is
checked again. `--record` rewrites the list with every unit that is clean now; `--all` ignores it.
Run by ./flip test after the build; exit 1 when any unit has findings.
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VERIFIED = os.path.join(ROOT, "tools", "tidy_verified.txt")
SOURCE_DIRS = ("agent/", "bench/", "core/", "sim_world/", "tests/", "tools/")


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def dependency_log(build_dir):
    """object path (relative to the build dir) -> the files it was compiled from."""
    out = run(["ninja", "-C", build_dir, "-t", "deps"]).stdout
    deps, current = {}, None
    for line in out.splitlines():
        if line and not line.startswith(" "):
            current = line.split(":", 1)[0]
            deps[current] = []
        elif current is not None and line.strip():
            deps[current].append(line.strip())
    return deps


def normalise(text, build_dir):
    return text.replace(os.path.abspath(build_dir), "<build>").replace(ROOT, "<root>")


def unit_key(entry, deps, build_dir, salt):
    command = entry.get("command") or " ".join(entry.get("arguments", []))
    output = re.search(r"\s-o\s+(\S+)", command)
    h = hashlib.sha256(salt)
    h.update(normalise(command, build_dir).encode())
    files = [entry["file"]]
    if output:
        files += deps.get(output.group(1), [])
    for path in sorted(set(files)):
        if path.startswith("/usr/"):
            continue  # Debian's headers: fixed by the package versions
        full = path if os.path.isabs(path) else os.path.join(build_dir, path)
        h.update(normalise(os.path.abspath(full), build_dir).encode())
        try:
            with open(full, "rb") as f:
                h.update(f.read())
        except OSError:
            h.update(b"<missing>")
    return h.hexdigest()


def tidy(build_dir, path):
    r = run(["clang-tidy", "-p", build_dir, "--quiet", path])
    findings = [l for l in (r.stdout + r.stderr).splitlines()
                if re.search(r": (warning|error): ", l)]
    return r.returncode == 0 and not findings, findings


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build"))
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--all", action="store_true", help="check every unit, ignore the list")
    parser.add_argument("--record", action="store_true",
                        help="rewrite tools/tidy_verified.txt with the units clean now")
    args = parser.parse_args()
    build_dir = os.path.abspath(args.build_dir)
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        entries = [e for e in json.load(f)
                   if os.path.relpath(e["file"], ROOT).startswith(SOURCE_DIRS)]
    version = run(["clang-tidy", "--version"]).stdout
    with open(os.path.join(ROOT, ".clang-tidy"), "rb") as f:
        salt = version.encode() + f.read()
    deps = dependency_log(build_dir)
    verified = set()
    if not args.all and os.path.exists(VERIFIED):
        with open(VERIFIED) as f:
            verified = {l.split()[0] for l in f if l.strip() and not l.startswith("#")}
    keys = {e["file"]: unit_key(e, deps, build_dir, salt) for e in entries}
    todo = sorted(p for p, k in keys.items() if k not in verified)
    print(f"check_tidy: {len(keys)} units, {len(keys) - len(todo)} verified clean before, "
          f"{len(todo)} to check", flush=True)
    clean = {p for p, k in keys.items() if k in verified}
    failed = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for path, (ok, findings) in zip(todo, pool.map(lambda p: tidy(build_dir, p), todo)):
            if ok:
                clean.add(path)
            else:
                failed[path] = findings
    for path, findings in sorted(failed.items()):
        print(f"check_tidy: {os.path.relpath(path, ROOT)}:", file=sys.stderr)
        for line in findings or ["clang-tidy failed without a finding (see its output)"]:
            print("  " + line.replace(ROOT + "/", ""), file=sys.stderr)
    if args.record:
        with open(VERIFIED, "w") as f:
            f.write("# SHA-256 of the inputs of each translation unit clang-tidy found clean "
                    "(tools/check_tidy.py --record)\n")
            for path in sorted(clean):
                f.write(f"{keys[path]} {os.path.relpath(path, ROOT)}\n")
    if failed:
        print(f"check_tidy: {len(failed)} unit(s) with findings", file=sys.stderr)
        return 1
    print(f"check_tidy: every unit is clean")
    return 0


if __name__ == "__main__":
    sys.exit(main())
