#!/usr/bin/env bash
# The newcomer's second command, and what CI runs: install what is missing, build, and run
# every test: the release build's suites, the browser tests of the page, a short soak, the
# engine and server suites again under ASan + UBSan, and each fuzz target for a short time.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each stage says when it starts (seconds since the start), so a log shows where time goes.
stage() { echo "== [$SECONDS s] $*"; }
stage "packages"
scripts/install-deps.sh
export CCACHE_DIR=${CCACHE_DIR:-$PWD/build/ccache}
# glibc's malloc asks for transparent huge pages (madvise) for its heap and large blocks:
# the suites fill many large grids, and each 4 KiB page was a fault of its own, dear in a
# virtual machine. The release suite ran in 86 s instead of 91 s (168 against 178 CPU s) and
# the node tests in 87 against 95 CPU s. It changes no result; the sanitizer programs have
# their own allocator, which does not read it. Not for `drift serve` (scripts/run.sh): a huge
# page backs 2 MiB at the first touch, so the search state's lazily zeroed pages fill in
# (bench/whole_level.sh: peak RSS 3.43 GB instead of 1.31 after the hierarchical routes).
export GLIBC_TUNABLES=${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.hugetlb=1

stage "release build: the binary, the test suites and the soak client"
# What the tests run (drift_test_programs, which each CMake folder adds its programs to); the
# benchmarks (bench/: no test runs them) are built later, beside the sanitizer suites.
release_start=$SECONDS
scripts/build.sh release drift_test_programs
# A release build that took under a minute came from the ccache (or was there already), and
# so will the sanitizer build: then it runs at normal priority, short as it is, so that its
# suites can start as soon as it is done; at nice 19 beside the busy release suite it got
# almost no CPU and held them back by 70 s. A cold one runs at nice 19.
sanitizer_nice=19
[ $((SECONDS - release_start)) -ge 60 ] || sanitizer_nice=0

# The sanitizer side runs from here on in the background, as one chain: its build (clang,
# ASan + UBSan, with the fuzz targets), cold at the lowest priority beside the release tests, the
# node tests and the soak, as those wait on sockets, pages and child processes for much of
# their time and the build takes the cores they leave idle (the README, the test command);
# then its suites and the fuzzing. With a cold cache the build ends after the soak, and the
# chain is what is left; with a warm one its suites start as soon as it is built, beside the
# release suite (whose server tests leave part of a core idle, waiting on sockets and child
# processes), the node tests and the soak, at normal priority (at the lowest they would
# starve beside a busy foreground, and their waits on sockets time out). The chain has its own
# process group (job control on for the start), so that it is stopped with the script; not
# its own session, as the kernel shares the cores between sessions before niceness counts
# (autogroups). Its output: build/sanitizer.log, printed at the end.
release_passed=build/release-tests.passed
rm -f "$release_passed"
stage "sanitizer build, then its suites and the fuzzing: started in the background (log: build/sanitizer.log)"
sanitizer_chain() {
  stage "sanitizer build (at nice $sanitizer_nice)"
  if ! nice -n "$sanitizer_nice" scripts/build.sh asan drift_test_programs; then
    echo "the sanitizer build failed" >&2
    return 1
  fi
  # The rest of the release build (the benchmarks), once the release suite has passed, at
  # the lowest priority beside the sanitizer suites: it takes what their waits on sockets and
  # child processes leave idle.
  (
    until [ -e "$release_passed" ]; do sleep 1; done
    nice -n 19 scripts/build.sh release > build/release-rest.log 2>&1
  ) &
  local rest=$!
  stage "sanitizer tests (and the benchmarks' release build beside them once the release suite has passed," \
    "log: build/release-rest.log)"
  # The mine_a / mine_b instances of the parameterised engine tests repeat their demo
  # instance's code on larger maps (minutes under ASan); they run in the release suite.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan --output-on-failure -j 2 -E '/"mine_[ab]"$' || return 1
  if ! wait "$rest"; then
    cat build/release-rest.log
    echo "the benchmarks' release build failed" >&2
    return 1
  fi
  stage "fuzzing (${DRIFT_FUZZ_SECONDS:-10} s a target)"
  scripts/fuzz.sh "${DRIFT_FUZZ_SECONDS:-10}"
}
set -m
sanitizer_chain > build/sanitizer.log 2>&1 &
chain=$!
set +m
stop_chain() { kill -- -"$chain" 2>/dev/null || true; }
trap stop_chain EXIT
trap 'stop_chain; exit 130' INT TERM
stage "release tests"
# Three at a time on two cores: the server suites wait on sockets and child processes, and a
# third test fills that time (122 s against 142 s at -j 2). The sanitizer suites keep the
# cores busy at -j 2 already.
ctest --test-dir build/release --output-on-failure -j 3
touch "$release_passed"

# The node tests mostly wait (on a paced simulation, a page's frames, nginx), so four of their
# six files run at once (the page in two, the 2 km level, Foxglove live and MCAP, nginx replicas).
stage "node tests: the page in headless chromium (playwright-core), the Foxglove client and MCAP reader, replicas behind nginx"
npm ci --no-audit --no-fund
npm run -s test:node

stage "soak (20 s: planners, simulations and uploads at once)"
bench/soak.sh 20

stage "sanitizer chain: waiting for it to finish"
chain_status=0
wait "$chain" || chain_status=$?
echo "---- build/sanitizer.log"
# The build's progress lines are kept out of the output: the log keeps them.
grep -v '^\[[ 0-9/%]*\]' build/sanitizer.log
[ "$chain_status" -eq 0 ] || { echo "the sanitizer chain failed (build/sanitizer.log, above)" >&2; exit 1; }
stage "all passed"
