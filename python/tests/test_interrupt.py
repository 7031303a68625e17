"""Ctrl-C stops a long run, and the GIL is released while hevis computes."""
import os
import signal
import sys
import threading
import time

import numpy as np
import pytest

import hevis

# About 2000 isolator points at a few ms each: seconds of work on two cores.
LONG = dict(freq_hz="lin:1:20:2000", settle_s=1, duration_s=2)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to itself is POSIX")
def test_ctrl_c_stops_a_long_sweep_promptly():
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            hevis.sweep("isolator", **LONG)
    finally:
        timer.cancel()
    elapsed = time.perf_counter() - start
    # stopped between blocks, long before the sweep's own seconds
    assert elapsed < 2.0, elapsed
    # and the interpreter goes on: a short sweep still runs
    assert hevis.sweep("isolator", freq_hz=5.0, settle_s=1, duration_s=2).num_rows == 1


def _free_rate():
    """Iterations per second of the counting loop alone."""
    count, end = 0, time.perf_counter() + 0.1
    while time.perf_counter() < end:
        count += 1
    return count / 0.1


def _python_share_while(call):
    """How fast a Python loop in this thread runs while ``call`` runs in another, as a share
    of its speed alone: near 0 if ``call`` holds the GIL, a good fraction if it releases it."""
    free = _free_rate()
    started, done = threading.Event(), threading.Event()
    span = []

    def work():
        started.set()
        t0 = time.perf_counter()
        call()
        span.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    count = 0
    while not done.is_set():
        count += 1
        time.perf_counter()
    worker.join()
    # the loop's iterations over the call's own duration
    return count / span[0] / free


def test_the_gil_is_released_during_a_sweep():
    share = _python_share_while(
        lambda: hevis.sweep("isolator", freq_hz="lin:1:20:200", settle_s=1, duration_s=2)
    )
    # holding the GIL, the loop would run only in the gaps of the call (under 2 %)
    assert share > 0.1, share


def test_the_gil_is_released_during_a_kernel():
    r = np.linspace(0.0, 0.05, 4_000_000)
    share = _python_share_while(lambda: hevis.cylinder_field(0.01, 0.02, 1.3, r, 0.011))
    assert share > 0.1, share
