#!/usr/bin/env python3
"""run.py: the mutation check. Applies each deliberate one-line mistake listed in
mutations.txt (next to this file), one at a time, runs the relevant tests, and reports
which mistakes the suite KILLED (some test failed, crashed or hung) and which SURVIVED.
Exits non-zero if any survived or any entry is invalid (its line is not found exactly
once, or the mutant does not build).

Kernel files (kernels/*.cl, kernels/*.h) are read at run time: the mutant is a copy of
kernels/ in a temporary folder that the unmodified test binary of --build reads through
CLSHADE_KERNEL_DIR, so no rebuild is needed. Host files (host/...) and the shared
headers (kernels/shared/*.h, compiled into the kernels AND into the host and the C++
reference) are mutated in a copy of the source tree, build-mutate/src, built
incrementally in build-mutate/build; the tests then read that copy's kernels too. The
working tree itself is never touched.

Usage: tests/mutate/run.py [--build build] [--only SUBSTRING[,...]] [--list] [--timeout S] [-j N]
Run by hand (not in CI): about 15 minutes on a 2-core machine.
"""
import argparse
import configparser
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MUTATE_DIR = os.path.join(ROOT, "build-mutate")

# Test groups, fastest and most telling first; a mutant is killed by the first that fails.
GROUPS = [
    "[end-to-end]~[examples]",
    "[frame]",
    "[framing]",
    "[setup]",
    "[coverage]",
    "[overflow]",
    "[async]",
    "[batch]~[cli]",
    "[interop]",
    "[program-cache]",
    "[kernel-args]",
    "[io]",
    "[determinism]",
    "[textures]",
    "[multisample]",
    "[examples]",
    "[ref]",
]
# Then every test none of those holds (the batches, the CLI, bad input, ...).
GROUPS.append("".join("~" + g.split("~")[0] for g in GROUPS))

# Test binaries beside clshade_tests run whole after the groups (each has its own
# reason to be apart: clshade_handover_tests replaces the global operator new).
OTHER_BINARIES = ["clshade_handover_tests"]


def load(path):
    cp = configparser.ConfigParser(interpolation=None, comment_prefixes=("#",), inline_comment_prefixes=None,
                                   delimiters=("=",), strict=True)
    cp.optionxform = str
    with open(path) as f:
        cp.read_file(f)
    out = []
    for name in cp.sections():
        sec = cp[name]
        out.append({"name": name, "file": sec["file"].strip(), "from": sec["from"], "to": sec["to"],
                    "note": sec.get("note", "").strip()})
    return out


def is_runtime_kernel(path):
    return path.startswith("kernels/") and not path.startswith("kernels/shared/")


def validate(m):
    full = os.path.join(ROOT, m["file"])
    if not os.path.isfile(full):
        return "no file " + m["file"]
    text = open(full).read()
    n = text.count(m["from"])
    if n != 1:
        return "the line is found %d times in %s" % (n, m["file"])
    if m["from"] == m["to"]:
        return "replacement equals the original"
    return None


def run_groups(binary, kernel_dir, timeout, log):
    """Runs the test groups in order; returns (killed, group, how, seconds)."""
    env = dict(os.environ)
    env.update({"POCL_DEVICES": "pthread", "POCL_CACHE_DIR": os.path.join(MUTATE_DIR, "pocl-cache"),
                "CLSHADE_DEVICE": "", "CLSHADE_KERNEL_DIR": kernel_dir})
    env.pop("CLSHADE_TESTS_ALLOW_NO_OPENCL", None)
    start = time.time()
    runs = [(binary, group) for group in GROUPS]
    runs += [(os.path.join(os.path.dirname(binary), other), other) for other in OTHER_BINARIES]
    for exe, group in runs:
        try:
            p = subprocess.run([exe, "--abort"] + ([group] if exe == binary else []), env=env,
                               cwd=os.path.dirname(binary), capture_output=True, text=True, errors="replace",
                               timeout=timeout)
        except subprocess.TimeoutExpired as e:
            out = e.stdout or ""
            log.write("--- %s: timeout after %ds\n%s\n" % (group, timeout, out if isinstance(out, str) else ""))
            return True, group, "timeout", time.time() - start
        if p.returncode != 0:
            out = p.stdout + p.stderr
            log.write("--- %s: exit %d\n%s\n" % (group, p.returncode, out[-6000:]))
            if re.search(r"building \S*clshade\.cl.*failed", out):
                return None, group, "kernel build error", time.time() - start
            how = "crash (signal %d)" % -p.returncode if p.returncode < 0 or "SIG" in out[-2000:] else "fails"
            return True, group, how, time.time() - start
    return False, "", "", time.time() - start


def sync_source_copy():
    """A fresh copy of the working tree (without .git and build folders) in
    build-mutate/src; file times are kept, so the incremental build there only rebuilds
    what changed since the last run."""
    src = os.path.join(MUTATE_DIR, "src")
    before = {}  # the last copy's contents: a file that differs now is stamped new below
    if os.path.isdir(src):
        for path in files_under(src):
            with open(path, "rb") as f:
                before[os.path.relpath(path, src)] = f.read()
        shutil.rmtree(src)
    ignore = shutil.ignore_patterns(".git", "build", "build-*", "__pycache__", "*.egg-info", "_skbuild", "dist")
    shutil.copytree(ROOT, src, ignore=ignore, copy_function=shutil.copy2, symlinks=True)
    # A file changed since the last copy may still be older than what the last run built
    # from it (a mutant, or the working tree edited and put back): make it newer.
    for path in files_under(src):
        with open(path, "rb") as f:
            if before.get(os.path.relpath(path, src)) != f.read():
                os.utime(path)
    return src


def files_under(root):
    for folder, _, names in os.walk(root):
        for name in names:
            path = os.path.join(folder, name)
            if os.path.isfile(path) and not os.path.islink(path):
                yield path


def build_copy(src, jobs, log):
    b = os.path.join(MUTATE_DIR, "build")
    # Configured every time (quick when nothing changed), so that a target added since
    # the last run exists before it is asked for.
    subprocess.run(["cmake", "-S", src, "-B", b, "-DCMAKE_BUILD_TYPE=Release"], check=True, capture_output=True)
    p = subprocess.run(["cmake", "--build", b, "-j%d" % jobs, "--target", "clshade_tests"] + OTHER_BINARIES,
                       capture_output=True, text=True, errors="replace")
    if p.returncode != 0:
        log.write(p.stdout[-4000:] + p.stderr[-4000:])
    return p.returncode == 0, os.path.join(b, "tests", "clshade_tests")


def main():
    ap = argparse.ArgumentParser(description="apply each listed mistake, run the tests, report survivors")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder of the working tree (kernel mutants)")
    ap.add_argument("--only", default="", help="only mutations whose name contains this (or one of these, comma-separated)")
    ap.add_argument("--list", action="store_true", help="list the mutations and check that each applies")
    ap.add_argument("--timeout", type=int, default=240, help="seconds per test group before a mutant counts as hung")
    ap.add_argument("-j", type=int, default=2, help="build jobs for host mutants")
    args = ap.parse_args()

    muts = [m for m in load(os.path.join(os.path.dirname(__file__), "mutations.txt")) if any(o in m["name"] for o in args.only.split(","))]
    bad = [(m, validate(m)) for m in muts]
    bad = [(m, e) for m, e in bad if e]
    for m, e in bad:
        print("INVALID %s: %s" % (m["name"], e))
    if args.list:
        for m in muts:
            print("%-34s %s" % (m["name"], m["file"]))
        print("%d mutations, %d invalid" % (len(muts), len(bad)))
        return 1 if bad else 0
    if bad:
        return 1

    os.makedirs(MUTATE_DIR, exist_ok=True)
    log = open(os.path.join(MUTATE_DIR, "mutate.log"), "w")
    binary = os.path.join(os.path.abspath(args.build), "tests", "clshade_tests")
    if not os.path.isfile(binary):
        print("no test binary %s: build the working tree first" % binary)
        return 1
    kernel_muts = [m for m in muts if is_runtime_kernel(m["file"])]
    host_muts = [m for m in muts if not is_runtime_kernel(m["file"])]
    results = []

    def report(m, verdict, group, how, secs):
        results.append((m, verdict, group, how, secs))
        print("%-9s %-34s %-22s %-24s %-18s %5.0fs" % (verdict, m["name"], m["file"], group, how, secs), flush=True)

    # The unmutated suite must pass, or every "kill" means nothing.
    killed, group, how, secs = run_groups(binary, os.path.join(ROOT, "kernels"), args.timeout, log)
    if killed is not False:
        print("the unmutated suite fails (%s, %s): see %s" % (group, how, log.name))
        return 1
    print("unmutated suite passes (%.0fs); %d kernel and %d host mutations" % (secs, len(kernel_muts), len(host_muts)), flush=True)

    # Kernel mutants: a mutated copy of kernels/, read at run time.
    for m in kernel_muts:
        with tempfile.TemporaryDirectory(prefix="clshade-mutant-") as tmp:
            kdir = os.path.join(tmp, "kernels")
            shutil.copytree(os.path.join(ROOT, "kernels"), kdir)
            path = os.path.join(kdir, os.path.relpath(m["file"], "kernels"))
            text = open(path).read()
            open(path, "w").write(text.replace(m["from"], m["to"], 1))
            log.write("=== %s\n" % m["name"])
            killed, group, how, secs = run_groups(binary, kdir, args.timeout, log)
        report(m, "INVALID" if killed is None else "KILLED" if killed else "SURVIVED", group, how, secs)

    # Host and shared-header mutants: a source copy, rebuilt incrementally.
    if host_muts:
        src = sync_source_copy()
        ok, copy_binary = build_copy(src, args.j, log)
        if not ok:
            print("the unmutated source copy does not build: see %s" % log.name)
            return 1
        for m in host_muts:
            path = os.path.join(src, m["file"])
            original = open(path).read()
            start = time.time()
            try:
                open(path, "w").write(original.replace(m["from"], m["to"], 1))
                log.write("=== %s\n" % m["name"])
                built, _ = build_copy(src, args.j, log)
                if not built:
                    report(m, "INVALID", "", "does not build", time.time() - start)
                    continue
                killed, group, how, secs = run_groups(copy_binary, os.path.join(src, "kernels"), args.timeout, log)
                report(m, "INVALID" if killed is None else "KILLED" if killed else "SURVIVED", group, how,
                       time.time() - start)
            finally:
                open(path, "w").write(original)
        build_copy(src, args.j, log)  # leave the copy built unmutated

    n = len(results)
    killed = sum(1 for r in results if r[1] == "KILLED")
    survived = [r for r in results if r[1] == "SURVIVED"]
    invalid = [r for r in results if r[1] == "INVALID"]
    print("\n%d mutations: %d killed, %d survived, %d invalid" % (n, killed, len(survived), len(invalid)))
    by_group = {}
    for r in results:
        if r[1] == "KILLED":
            by_group[r[2]] = by_group.get(r[2], 0) + 1
    for g in GROUPS:
        if g in by_group:
            print("  killed by %-24s %d" % (g, by_group[g]))
    for r in survived:
        print("SURVIVED: %s (%s)%s" % (r[0]["name"], r[0]["file"], " - " + r[0]["note"] if r[0]["note"] else ""))
    for r in invalid:
        print("INVALID: %s (%s): %s" % (r[0]["name"], r[0]["file"], r[3]))
    print("log: %s" % log.name)
    return 1 if survived or invalid else 0


if __name__ == "__main__":
    sys.exit(main())
