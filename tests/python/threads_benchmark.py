#!/usr/bin/python3
"""Two scenarios run in two Python threads against one after the other (nsq.run releases the
GIL). Prints the wall times and the speed-up, the best of REPEATS each; checks only that the
threads' results equal the sequential ones bit for bit (a figure, not a timed assertion).

  PYTHONPATH=build/app/python /usr/bin/python3 tests/python/threads_benchmark.py [REPEATS]
"""

import os
import sys
import threading
import time

import nsq

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENARIOS = [os.path.join(REPO, "scenarios", "paper", "fig5_approach_link4.yaml"),
             os.path.join(REPO, "scenarios", "approaches", "front_box.yaml")]
WALL_CLOCK = ("wall_time_s", "realtime_factor")


def deterministic(result):
    return {k: v for k, v in result.summary.items() if k not in WALL_CLOCK}


def sequential(scenarios):
    start, cpu = time.perf_counter(), time.process_time()
    results = [nsq.run(s, "projected", timeseries=False) for s in scenarios]
    return time.perf_counter() - start, time.process_time() - cpu, results


def threaded(scenarios):
    results = [None] * len(scenarios)

    def work(i):
        results[i] = nsq.run(scenarios[i], "projected", timeseries=False)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(scenarios))]
    start, cpu = time.perf_counter(), time.process_time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - start, time.process_time() - cpu, results


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    scenarios = [nsq.load_scenario(path) for path in SCENARIOS]
    best_sequential = best_threaded = float("inf")
    cpu_threaded = 0.0
    for _ in range(repeats):
        t_seq, _, r_seq = sequential(scenarios)
        t_thr, c_thr, r_thr = threaded(scenarios)
        if [deterministic(r) for r in r_seq] != [deterministic(r) for r in r_thr]:
            print("threads_benchmark: the threads' results differ from the sequential runs")
            return 1
        best_sequential = min(best_sequential, t_seq)
        if t_thr < best_threaded:
            best_threaded, cpu_threaded = t_thr, c_thr
    names = ", ".join(s.name for s in scenarios)
    print("two runs (%s, projected), best of %d on %d cores (load average %.1f):"
          % (names, repeats, os.cpu_count(), os.getloadavg()[0]))
    print("  one after the other  %.3f s" % best_sequential)
    print("  two Python threads   %.3f s (process CPU time %.3f s: %.2f cores busy)"
          % (best_threaded, cpu_threaded, cpu_threaded / best_threaded))
    print("  speed-up             %.2fx" % (best_sequential / best_threaded))
    return 0


if __name__ == "__main__":
    sys.exit(main())
