#!/usr/bin/env python3
"""run.py: the mutation check. Applies each deliberate mistake listed in mutations.txt
(next to this file), one at a time, runs the tests, and reports each entry as KILLED
(some test failed, crashed or hung), SURVIVED, STALE (its anchor is not found exactly
once: anchor.py, README.md "Anchors") or INVALID (the mutant does not build, or `to`
equals `from`), then `N mutations: N killed, N survived, N stale, N invalid`. Exits
non-zero if anything survived, is stale or is invalid.

Kernel files (kernels/*.cl, kernels/*.h) are read at run time: the mutant is a copy of
kernels/ in a temporary folder that the unmodified test binary of --build reads through
CLSHADE_KERNEL_DIR, so no rebuild is needed. Host files (host/...) and the shared
headers (kernels/shared/*.h, compiled into the kernels AND into the host and the C++
reference) are mutated in a copy of the source tree, build-mutate/src, built
incrementally in build-mutate/build; the tests then read that copy's kernels too. The
working tree itself is never touched. Which of the two an entry is depends on the file
its anchor is found in, not on its `file` pattern.

Usage: tests/mutate/run.py [--only NAME[,...]] [--check | --list] [--build build] [--timeout S] [-j N]
  --check  only resolve the anchors and report stale ones (no build, no tests, a second)
  --list   the same, with each entry's place (file:line)
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchor  # noqa: E402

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


def is_runtime_kernel(path):
    """A file the test binary reads at run time (not compiled into the host)."""
    return path.startswith("kernels/") and not path.startswith("kernels/shared/")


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


def write_mutant(path, m, loc):
    """Writes the mutant into path, a copy of loc's file; returns the original text, or
    None (and writes nothing) if the copy no longer has the fragment at loc."""
    with open(path) as f:
        original = f.read()
    if not anchor.fold(m["from"]).fullmatch(original, loc.start, loc.end):
        return None
    with open(path, "w") as f:
        f.write(anchor.apply(original, loc, m["to"]))
    return original


def check(muts, tree):
    """Resolves every entry: (entry, Location or None, why stale, why invalid)."""
    out = []
    for m in muts:
        bad = anchor.invalid(m)
        loc, stale = (None, None) if bad else anchor.resolve(m, tree)
        out.append((m, loc, stale, bad))
    return out


def summary(n, counts):
    return "%d mutations: %s" % (n, ", ".join("%d %s" % (counts.get(k, 0), k.lower())
                                              for k in ("KILLED", "SURVIVED", "STALE", "INVALID")))


def main():
    ap = argparse.ArgumentParser(description="apply each listed mistake, run the tests, report "
                                             "killed/survived/stale/invalid")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder of the working tree (kernel mutants)")
    ap.add_argument("--only", default="", help="only mutations whose name contains this (or one of these, comma-separated)")
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="only check the anchors: report stale entries (no build, no tests)")
    mode.add_argument("--list", action="store_true", help="as --check, and list every entry with its place")
    ap.add_argument("--timeout", type=int, default=240, help="seconds per test group before a mutant counts as hung")
    ap.add_argument("-j", type=int, default=2, help="build jobs for host mutants")
    ap.add_argument("--mutations", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "mutations.txt"),
                    help="the list (default: mutations.txt beside run.py)")
    args = ap.parse_args()

    muts = [m for m in anchor.load(args.mutations) if any(o in m["name"] for o in args.only.split(","))]
    checked = check(muts, anchor.Tree(ROOT))
    counts = {}
    for m, loc, stale, bad in checked:
        if stale or bad:
            verdict = "STALE" if stale else "INVALID"
            counts[verdict] = counts.get(verdict, 0) + 1
            print("%-9s %-40s %s" % (verdict, m["name"], stale or bad))
        elif args.list:
            print("%-9s %-40s %r" % ("ok", m["name"], loc))
    if args.check or args.list:
        print("%d mutations: %d stale, %d invalid" % (len(muts), counts.get("STALE", 0), counts.get("INVALID", 0)))
        return 1 if counts else 0
    runnable = [(m, loc) for m, loc, stale, bad in checked if not stale and not bad]

    binary = os.path.join(os.path.abspath(args.build), "tests", "clshade_tests")
    if not os.path.isfile(binary):
        print("no test binary %s: build the working tree first (or name its build folder with --build)" % binary)
        return 1
    os.makedirs(MUTATE_DIR, exist_ok=True)
    log = open(os.path.join(MUTATE_DIR, "mutate.log"), "w")
    kernel_muts = [(m, loc) for m, loc in runnable if is_runtime_kernel(loc.file)]
    host_muts = [(m, loc) for m, loc in runnable if not is_runtime_kernel(loc.file)]
    results = []

    def report(m, loc, verdict, group, how, secs):
        results.append((m, verdict, group, how))
        counts[verdict] = counts.get(verdict, 0) + 1
        print("%-9s %-40s %-30s %-24s %-18s %5.0fs" % (verdict, m["name"], repr(loc), group, how, secs), flush=True)

    # The unmutated suite must pass, or every "kill" means nothing.
    killed, group, how, secs = run_groups(binary, os.path.join(ROOT, "kernels"), args.timeout, log)
    if killed is not False:
        print("the unmutated suite fails (%s, %s): see %s" % (group, how, log.name))
        return 1
    print("unmutated suite passes (%.0fs); %d kernel and %d host mutations" % (secs, len(kernel_muts), len(host_muts)), flush=True)

    # Kernel mutants: a mutated copy of kernels/, read at run time.
    for m, loc in kernel_muts:
        with tempfile.TemporaryDirectory(prefix="clshade-mutant-") as tmp:
            kdir = os.path.join(tmp, "kernels")
            shutil.copytree(os.path.join(ROOT, "kernels"), kdir)
            if write_mutant(os.path.join(kdir, os.path.relpath(loc.file, "kernels")), m, loc) is None:
                report(m, loc, "INVALID", "", "source changed since the check", 0)
                continue
            log.write("=== %s (%r)\n" % (m["name"], loc))
            killed, group, how, secs = run_groups(binary, kdir, args.timeout, log)
        report(m, loc, "INVALID" if killed is None else "KILLED" if killed else "SURVIVED", group, how, secs)

    # Host and shared-header mutants: a source copy, rebuilt incrementally.
    if host_muts:
        src = sync_source_copy()
        ok, copy_binary = build_copy(src, args.j, log)
        if not ok:
            print("the unmutated source copy does not build: see %s" % log.name)
            return 1
        for m, loc in host_muts:
            path = os.path.join(src, loc.file)
            start = time.time()
            original = write_mutant(path, m, loc)
            if original is None:
                report(m, loc, "INVALID", "", "source changed since the check", 0)
                continue
            try:
                log.write("=== %s (%r)\n" % (m["name"], loc))
                built, _ = build_copy(src, args.j, log)
                if not built:
                    report(m, loc, "INVALID", "", "does not build", time.time() - start)
                    continue
                killed, group, how, secs = run_groups(copy_binary, os.path.join(src, "kernels"), args.timeout, log)
                report(m, loc, "INVALID" if killed is None else "KILLED" if killed else "SURVIVED", group, how,
                       time.time() - start)
            finally:
                with open(path, "w") as f:
                    f.write(original)
        build_copy(src, args.j, log)  # leave the copy built unmutated

    print("\n" + summary(len(muts), counts))
    by_group = {}
    for m, verdict, group, how in results:
        if verdict == "KILLED":
            by_group[group] = by_group.get(group, 0) + 1
    for g in GROUPS + OTHER_BINARIES:
        if g in by_group:
            print("  killed by %-24s %d" % (g, by_group[g]))
    for m, verdict, group, how in results:
        if verdict == "SURVIVED":
            print("SURVIVED: %s%s" % (m["name"], " (its note: %s)" % m["note"] if m["note"] else ""))
        elif verdict == "INVALID":
            print("INVALID: %s: %s" % (m["name"], how))
    for m, loc, stale, bad in checked:
        if stale or bad:
            print("%s: %s: %s" % ("STALE" if stale else "INVALID", m["name"], stale or bad))
    print("log: %s" % log.name)
    return 1 if any(counts.get(k) for k in ("SURVIVED", "STALE", "INVALID")) else 0


if __name__ == "__main__":
    sys.exit(main())
