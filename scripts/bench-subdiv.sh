#!/usr/bin/env bash
# Subdivision benchmark, knotwork against OpenSubdiv (cpp-tests/osd_bench/osd_bench), written into
# BENCHMARKS.md as the section "Subdivision vs OpenSubdiv" (replaced if present, the rest of the
# file kept). Every case runs in a fresh process so that its peak memory is its own; knotwork runs
# with RAYON_NUM_THREADS=1 and 2, OpenSubdiv (single-threaded Far) once.
#
# Usage: scripts/bench-subdiv.sh [--no-build] [--sizes "100000 1000000"] [--levels "1 2 3"]
#                                [--max-level-large 2] [--reps 3] [--out BENCHMARKS.md]
#   --max-level-large N  highest level for meshes of 1M faces or more (level 3 of a 1M-quad
#                        mesh is 64M faces: more memory than this machine can spare)
#   --jobs "refine stencils apply"  which jobs to run (default all three; the section written
#                        holds only their tables, so use --out for a partial run)
#   --thp                run every case with GLIBC_TUNABLES=glibc.malloc.hugetlb=1 (malloc asks
#                        for transparent huge pages, so fresh memory faults in 2 MiB at a time)
#                        and write the section "Subdivision vs OpenSubdiv, huge pages" instead
#   --warm               run every case with glibc's mmap and trim thresholds raised past any
#                        allocation (GLIBC_TUNABLES), so memory freed by one repetition is reused,
#                        already faulted in, by the next; writes "Subdivision vs OpenSubdiv, warm
#                        heap" (the best repetition then has no fresh-page cost)
# A case is skipped, and listed as skipped, when MemAvailable is under 6 GiB before it starts.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build=1 sizes="100000 1000000" levels="1 2 3" max_large=2 reps=3 out="$root/BENCHMARKS.md" thp=0 warm=0
jobs="refine stencils apply"
while [ $# -gt 0 ]; do
  case "$1" in
    --no-build) build=0 ;;
    --sizes) sizes="$2"; shift ;;
    --levels) levels="$2"; shift ;;
    --max-level-large) max_large="$2"; shift ;;
    --reps) reps="$2"; shift ;;
    --out) out="$2"; shift ;;
    --thp) thp=1 ;;
    --warm) warm=1 ;;
    --jobs) jobs="$2"; shift ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
if [ "$build" = 1 ]; then
  rm -rf "$root/build/prefix"
  "$root/scripts/install.sh" "$root/build/prefix" >/dev/null
  cmake -S "$root/cpp-tests" -B "$root/build/cpp" -DCMAKE_PREFIX_PATH="$root/build/prefix" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$root/build/cpp" -j2 --target osd_bench >/dev/null
fi
bench="$root/build/cpp/osd_bench/osd_bench"
[ -x "$bench" ] || { echo "no $bench (OpenSubdiv missing?)" >&2; exit 1; }

if [ "$thp" = 1 ]; then export GLIBC_TUNABLES=glibc.malloc.hugetlb=1; fi
if [ "$warm" = 1 ]; then
  export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=4294967296:glibc.malloc.trim_threshold=17179869184
fi
results="$(mktemp)"
trap 'rm -f "$results"' EXIT
mem_ok() { awk '/MemAvailable/ { exit ($2 < 6 * 1024 * 1024) }' /proc/meminfo; }
run() {  # threads job lib scheme faces level
  local threads="$1"; shift
  if ! mem_ok; then echo "SKIPPED $* (memory)" | tee -a "$results"; return; fi
  local line
  if line="$(RAYON_NUM_THREADS="$threads" "$bench" "$@" "$r" | grep '^RESULT')"; then
    echo "$line $threads" | tee -a "$results"
  else
    echo "SKIPPED $* (failed)" | tee -a "$results"
  fi
}
for scheme in catmark loop; do
  for faces in $sizes; do
    for level in $levels; do
      if [ "$faces" -ge 1000000 ] && [ "$level" -gt "$max_large" ]; then continue; fi
      r="$reps"
      if [ "$faces" -ge 1000000 ]; then r=2; fi
      for job in $jobs; do
        run 1 "$job" osd "$scheme" "$faces" "$level"
        run 1 "$job" kw "$scheme" "$faces" "$level"
        run 2 "$job" kw "$scheme" "$faces" "$level"
      done
    done
  done
done

python3 - "$results" "$out" "$sizes" "$max_large" "$thp" "$warm" "$reps" <<'PY'
import re, subprocess, sys, datetime
results, out, sizes, max_large, thp = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5] == "1"
warm, reps = sys.argv[6] == "1", sys.argv[7]
title = ("Subdivision vs OpenSubdiv, huge pages" if thp else
         "Subdivision vs OpenSubdiv, warm heap" if warm else "Subdivision vs OpenSubdiv")
rows, skipped = {}, []
for line in open(results):
    f = line.split()
    if f[0] == "SKIPPED":
        skipped.append(" ".join(f[1:]))
        continue
    job, lib, scheme, faces, level, verts, first, best, rss, extra, table, threads = f[1:]
    key = (scheme, int(faces), int(level), job)
    rows.setdefault(key, {})[(lib, int(threads))] = dict(
        verts=int(verts), first=float(first), best=float(best), rss=int(rss) / 1024,
        extra=float(extra), table=int(table))

def mv(d):
    return d["verts"] / d["best"] / 1e6

cpu = subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"],
                     capture_output=True, text=True).stdout.strip()
date = datetime.date.today().isoformat()
titles = {"refine": "(a) topology refinement + interpolation of positions",
          "stencils": "(b) stencil table creation (refiner built beforehand)",
          "apply": "(c) stencil application (3 doubles per point)"}
s = [f"## {title}", ""]
if thp:
    s += ["The same benchmark with `GLIBC_TUNABLES=glibc.malloc.hugetlb=1` (`--thp`): glibc's malloc",
          "asks for transparent huge pages (the system setting is `madvise`), so fresh memory faults",
          "in 2 MiB at a time instead of 4 KiB. Both libraries use the same allocator.", ""]
if warm:
    s += ["The same benchmark with glibc's mmap and trim thresholds raised past any allocation",
          "(`--warm`: `GLIBC_TUNABLES=glibc.malloc.mmap_threshold=4294967296:glibc.malloc.trim_threshold=17179869184`):",
          "every allocation comes from the heap and freed memory stays there, so from the second",
          "repetition on both libraries write into pages already faulted in. The best time is then",
          "the work itself; the first repetition (in parentheses) still pays for fresh pages.", ""]
s += [f"Measured {date} by `scripts/bench-subdiv.sh` on this project's 2-core machine ({cpu}, a",
      "shared VM: other sessions were building and testing at the same time, so the numbers are",
      "noisy; a fresh process per case). knotwork through its C ABI, OpenSubdiv 3.5.0 (Debian",
      "`libosd-dev`, Far, double precision, single-threaded: its only multi-threaded stencil",
      "evaluators are float-only) in the same executable, `cpp-tests/osd_bench/osd_bench`. Meshes:",
      "closed torus grids of quads (catmark) and the same grids triangulated (loop). Times are the",
      f"best of the repetitions (buffers reused; {reps} repetitions, 2 for 1M faces) with the first",
      "repetition (fresh buffers, pages faulting in) in parentheses. Mvert/s = output vertices per",
      "second of the best time. Speed-up = OpenSubdiv time / knotwork time (above 1: knotwork",
      "faster). Peak memory is the process's `ru_maxrss` (mesh and refiner included).",
      f"Meshes of 1M faces run up to level {max_large} (level 3 is 64M quads, beyond the memory this",
      "machine can spare).", ""]
s += ["Output of the two libraries is compared bit for bit by `osd_bench --quick` (a ctest): refined",
      "points, stencil tables (same entries, same order, same weights) and applied stencils are",
      "identical. `test_osd_stencils` checks the tables entry by entry on tori, a creased and holed",
      "cube and bilinear meshes.", ""]
for job in ("refine", "stencils", "apply"):
    if not any(k[3] == job for k in rows):
        continue
    s += [f"### {titles[job]}", ""]
    head = "| scheme | faces | level | out verts | OpenSubdiv ms | knotwork 1T ms | knotwork 2T ms | OSD Mvert/s | kw 1T Mvert/s | kw 2T Mvert/s | speed-up 1T | speed-up 2T | peak MiB OSD / kw 1T / kw 2T |"
    if job == "apply":
        head += " stream kw table ms | apply kw 1T / stream | table MiB OSD / kw |"
    if job == "stencils":
        head += " kw raw two-call ms |"
    if job == "refine":
        head += " of which topology ms OSD / kw 1T / kw 2T |"
    s.append(head)
    s.append("|" + "---|" * 3 + "---:|" * (head.count("|") - 4))
    for key in sorted(k for k in rows if k[3] == job):
        d = rows[key]
        o, k1, k2 = d.get(("osd", 1)), d.get(("kw", 1)), d.get(("kw", 2))
        if not (o and k1 and k2):
            continue
        cell = lambda x: f"{x['best']*1e3:.1f} ({x['first']*1e3:.1f})"
        line = (f"| {key[0]} | {key[1]} | {key[2]} | {k1['verts']} | {cell(o)} | {cell(k1)} | {cell(k2)} "
                f"| {mv(o):.1f} | {mv(k1):.1f} | {mv(k2):.1f} | {o['best']/k1['best']:.2f} "
                f"| {o['best']/k2['best']:.2f} | {o['rss']:.0f} / {k1['rss']:.0f} / {k2['rss']:.0f} |")
        if job == "apply":
            line += (f" {k1['extra']*1e3:.1f} | {k1['best']/k1['extra']:.2f} "
                     f"| {o['table']/2**20:.0f} / {k1['table']/2**20:.0f} |")
        if job == "stencils":
            line += f" {k1['extra']*1e3:.1f} |"
        if job == "refine":
            line += f" {o['extra']*1e3:.1f} / {k1['extra']*1e3:.1f} / {k2['extra']*1e3:.1f} |"
        s.append(line)
    s.append("")
if skipped:
    s += ["Skipped cases: " + "; ".join(skipped) + ".", ""]
try:
    text = open(out).read()
except FileNotFoundError:
    text = ""
m = re.search(r"^## " + re.escape(title) + r"\n.*?(?=^## |\Z)", text, re.S | re.M)
section = "\n".join(s)
if m:
    text = text[:m.start()] + section + "\n" + text[m.end():]
else:
    text = text.rstrip("\n") + "\n\n" + section
open(out, "w").write(text.rstrip("\n") + "\n")
print(f"wrote {out}")
PY
