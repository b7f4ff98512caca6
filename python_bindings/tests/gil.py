"""Whether a call releases the GIL, observed from another Python thread."""

from __future__ import annotations

import sys
import threading


def measure_main_thread_ticks(call) -> int:
    """How often the main thread runs a loop iteration while `call` runs in a worker thread.

    With a long switch interval the worker is never asked to drop the GIL during `call`, so a
    call that holds the GIL leaves the main thread frozen (0 ticks; `sum(range(10**7))` does
    exactly that), while a call that releases it lets the main thread spin the whole time."""
    started, ticks = threading.Event(), 0
    worker = threading.Thread(target=lambda: (started.set(), call()))
    old = sys.getswitchinterval()
    sys.setswitchinterval(0.25)
    try:
        worker.start()
        started.wait()
        while worker.is_alive():
            ticks += 1
        worker.join()
    finally:
        sys.setswitchinterval(old)
    return ticks


def releases_the_gil(call, attempts: int = 5) -> bool:
    """True when the main thread ran Python code while `call` ran in a worker thread.

    A call that holds the GIL gives 0 ticks every time; one that releases it can still give
    few when the machine is so busy that the main thread is not scheduled during the call, so
    the best of a few attempts counts."""
    for _ in range(attempts):
        if measure_main_thread_ticks(call) > 1000:
            return True
    return False
