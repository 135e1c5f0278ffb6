"""Long calls release the GIL and honour Ctrl-C; nothing crashes the interpreter.

Truth: timings measured in the test itself (another thread runs while a call is in Rust; a
SIGINT sent during a call raises KeyboardInterrupt well before the call would have ended).
"""

import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import hyflight

REPO = Path(__file__).resolve().parents[2]
HYBRID = REPO / "cases" / "paper" / "m2100_of1.9_controlled.toml"


def big_batch(n):
    return {
        "fuel": ["C8H16,1-octene"] * n,
        "fuel_temperature_K": np.full(n, 298.15),
        "oxidizer": ["O2"] * n,
        "oxidizer_temperature_K": np.full(n, 298.15),
        "products": ["paper"] * n,
        "of": np.linspace(1.2, 2.6, n),
        "chamber_pressure_Pa": np.full(n, 3e6),
        "area_ratio": np.full(n, 5.0),
        "frozen": np.zeros(n, dtype=bool),  # shifting: the slow kind
    }


def test_fly_releases_the_gil():
    s = hyflight.Scenario.load(HYBRID)
    ticks = []
    done = threading.Event()

    def fly():
        s.fly()
        done.set()

    th = threading.Thread(target=fly)
    t0 = time.perf_counter()
    th.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    elapsed = time.perf_counter() - t0
    # With the GIL held for the whole flight this thread could not tick during it.
    assert elapsed > 0.02 and len(ticks) > 5, (elapsed, len(ticks))


def interrupt_after(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to self")
def test_ctrl_c_stops_a_batch_early():
    rows = big_batch(4000)
    t0 = time.perf_counter()
    hyflight.rocket_batch(rows)
    full = time.perf_counter() - t0
    rows = big_batch(40000)  # about 10 times longer
    timer = interrupt_after(0.2)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        hyflight.rocket_batch(rows)
    timer.join()
    assert time.perf_counter() - t0 < 0.2 + 0.5 * 10 * full


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to self")
def test_ctrl_c_returns_from_a_campaign_at_once():
    timer = interrupt_after(0.3)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        hyflight.paper()
    timer.join()
    assert time.perf_counter() - t0 < 1.5
    time.sleep(0)  # the abandoned campaign finishes on its worker thread


def test_wrong_types_raise_and_do_not_crash():
    with pytest.raises(TypeError):
        hyflight.Scenario.load(42)
    with pytest.raises(TypeError):
        hyflight.rocket(fuel=None, oxidizer="O2", of=6.0, pc=3e6, area_ratio=5)
    with pytest.raises(hyflight.InputError):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=[6.0], pc=3e6, area_ratio=5)
    with pytest.raises(hyflight.InputError):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc=None, area_ratio=5)
    out = hyflight.rocket_batch({**big_batch(3), "of": [object(), float("inf"), 2.0]})
    assert out["error"][0].startswith("of: <object") and out["error"][1] == "of: 'inf' is not a finite number"
    assert out["error"][2] == ""


def test_errors_are_exceptions_of_the_package():
    assert issubclass(hyflight.InputError, ValueError)
    assert issubclass(hyflight.SolveError, RuntimeError)
    assert hyflight.InputError.__module__ == "hyflight"
    assert hyflight.InputError.__doc__ and hyflight.SolveError.__doc__
