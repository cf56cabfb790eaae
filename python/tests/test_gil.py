"""The GIL is released while the library computes: with one rayon thread, a pure-Python loop
in another thread keeps at least 80 % of its rate while a prediction runs in its interpreter,
compared with its rate while the same prediction runs in another process.

Why the comparison is with a prediction elsewhere, not with the loop alone: a CPU whose two
logical cores share one physical core (SMT), or a host busy with other guests, slows the loop
whenever the other core computes, GIL or no GIL. The same prediction in a second process, on
the same core, loads the machine the same way but cannot touch this interpreter's GIL, so the
ratio measures the GIL alone. Holding the GIL through the call would stall the loop for the
whole call: no 25 ms window would fit inside it (ratio 0).

The probe counts loop turns in 25 ms windows the whole time. Each round runs the prediction
here, then at once the same prediction in the control process, and compares the medians of
the windows inside each. Virtual machines here switch between a fast and a slow state of the
loop (rates 11 and 6.5 million turns per second, in spells of seconds, whatever the other core
does; seen alone, here and in the control), so one round can straddle a switch: the test
takes the best of five rounds. A GIL held for part of every call lowers every round.

On a machine busy with other work the kernel gives each session (autogroup) a fair share of
the CPUs and splits it among the session's runnable threads. So the probe runs in a session of
its own (the control process joins it) whose autogroup gets the highest priority when the
kernel allows it (root), the probe on CPU 0 and both predictions (the main thread with rayon's
one worker, which inherits its affinity, and the control process) on CPU 1."""

from __future__ import annotations

from conftest import python_cmd

SCENARIO = (
    'roadvib.Scenario.example("fe7-plateau")'
    '.with_({"computation.n_samples": 256, "computation.dt_s": 0.02})'
)

# The control: the same prediction in a process of its own, on request, with its clock
# readings (perf_counter is CLOCK_MONOTONIC on Linux: one clock for every process).
CONTROL = f"""
import os, sys, time
os.sched_setaffinity(0, {{1}})
import roadvib
s = {SCENARIO}
print("ready", flush=True)
for line in sys.stdin:
    start = time.perf_counter()
    roadvib.predict(s, cache_dir=False, warn=False)
    print(start, time.perf_counter(), flush=True)
"""

PROBE = rf"""
import os, statistics, subprocess, sys, threading, time, roadvib

try:  # see the module doc: this session's autogroup first (not permitted: measured as it is)
    with open("/proc/self/autogroup", "w") as f:
        f.write("-20")
except OSError:
    pass

# A site computed cold without a store: about half a second of one core.
s = {SCENARIO}
control = subprocess.Popen([sys.executable, "-c", {CONTROL!r}], stdin=subprocess.PIPE,
                           stdout=subprocess.PIPE, text=True)
assert control.stdout.readline().strip() == "ready"
windows = []  # (start, end, turns per second)
done = threading.Event()

def probe():
    os.sched_setaffinity(0, {{0}})
    while not done.is_set():
        n, start = 0, time.perf_counter()
        end = start + 0.025
        while time.perf_counter() < end:
            n += 1
        windows.append((start, time.perf_counter(), n / (time.perf_counter() - start)))

os.sched_setaffinity(0, {{1}})  # this thread (and the rayon worker it starts)
t = threading.Thread(target=probe)
t.start()
rounds = []  # ((start, end) here, (start, end) in the control)
for _ in range(5):
    time.sleep(0.2)
    start = time.perf_counter()
    roadvib.predict(s, cache_dir=False, warn=False)
    here = (start, time.perf_counter())
    control.stdin.write("go\n")
    control.stdin.flush()
    rounds.append((here, tuple(map(float, control.stdout.readline().split()))))
time.sleep(0.2)
done.set()
t.join()
control.stdin.close()
control.wait()

def within(span):
    return [r for a, b, r in windows if span[0] <= a and b <= span[1]]

for here, elsewhere in rounds:
    h, e = within(here), within(elsewhere)
    print(statistics.median(h) if h else 0.0, statistics.median(e) if e else 0.0, len(h), len(e))
"""


def test_a_python_thread_keeps_its_rate_while_predict_runs():
    p = python_cmd(PROBE, env={"RAYON_NUM_THREADS": "1"}, new_session=True)
    assert p.returncode == 0, p.stderr
    rounds = [[float(v) for v in line.split()] for line in p.stdout.splitlines()]
    assert len(rounds) == 5 and all(n_elsewhere >= 4 for *_, n_elsewhere in rounds), p.stdout
    ratios = [here / elsewhere for here, elsewhere, _, _ in rounds]
    assert max(ratios) >= 0.8, ratios
