"""Long calls release the GIL and stop on Ctrl-C with rmdp.Interrupted (a KeyboardInterrupt): a
compilation, confined or in process (test_learning.py has the learners')."""

import _thread
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import rmdp


@pytest.fixture
def interrupt_after():
    """Simulates Ctrl-C: interrupt_after(t) raises SIGINT's KeyboardInterrupt in the main thread
    after t seconds; a timer still pending when the test ends is cancelled."""
    timers = []

    def start(seconds):
        timer = threading.Timer(seconds, _thread.interrupt_main)
        timers.append(timer)
        timer.start()

    yield start
    for timer in timers:
        timer.cancel()


def test_a_small_grid_compiles(grid_path):
    task = rmdp.Domain(grid_path(4)).compile()
    assert task.num_states == 16


def test_ctrl_c_stops_a_confined_compilation(grid_path, interrupt_after):
    domain = rmdp.Domain(grid_path(700))  # 490,000 states: seconds of work
    start = time.monotonic()
    interrupt_after(0.5)
    with pytest.raises(rmdp.Interrupted) as caught:
        domain.compile()
    assert time.monotonic() - start < 4.0
    assert isinstance(caught.value, KeyboardInterrupt)
    assert isinstance(caught.value.__cause__, KeyboardInterrupt)
    assert "stopped" in str(caught.value)
    # The process is fine afterwards: the next compilation works.
    assert rmdp.Domain(grid_path(3)).compile().num_states == 9


def test_ctrl_c_stops_an_in_process_compilation(grid_path):
    # In process, the compilation runs on the calling thread (the Prolog engine is bound to it):
    # a child interpreter, so that this one never starts an engine.
    path = grid_path(700)
    script = textwrap.dedent(f"""
        import _thread, threading, time, rmdp
        domain = rmdp.Domain({path!r})
        threading.Timer(0.5, _thread.interrupt_main).start()
        start = time.monotonic()
        try:
            domain.compile(rmdp.CompileSettings(confined=False))
        except rmdp.Interrupted as e:
            print("interrupted", round(time.monotonic() - start, 1), e)
    """)
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("interrupted"), out.stdout + out.stderr
    assert float(out.stdout.split()[1]) < 4.0
