"""studies.spatial.sweep.stopTimers ends PyFoam's self re-arming polling timers even when one of their
callbacks is running at that moment (the race that once kept the showcase from exiting: the
callback re-armed a timer after FoamThread.stopTimer had cancelled the old one).

A stand-in for FoamThread whose two timers re-arm themselves from their callbacks, as PyFoam's
getLinuxMem and checkForStopFile do; stopTimers is called while a callback is inside, after its
timer fired and before it re-arms. Afterwards no callback may run again and no timer thread may
be left.
"""
import threading
import time
from types import SimpleNamespace

from studies.spatial.sweep import stopTimers


def test_stop_timers_while_a_callback_runs():
    thread = SimpleNamespace(timer=None, timer2=None)
    inside, calls = threading.Event(), []

    def poll(name, first):
        calls.append(name)
        if first:
            inside.set()
            time.sleep(0.2)          # stopTimers runs now: this timer has fired, its callback not ended
        t = threading.Timer(0.01, poll, args=(name, False))
        setattr(thread, name, t)
        t.start()

    for name, delay in (("timer", 0), ("timer2", 0.5)):
        t = threading.Timer(delay, poll, args=(name, name == "timer"))
        setattr(thread, name, t)
        t.start()
    assert inside.wait(5)
    stopTimers(SimpleNamespace(run=thread))
    n = len(calls)
    time.sleep(0.3)
    assert len(calls) == n                       # no callback since: the chains are ended
    assert not thread.timer.is_alive() and not thread.timer2.is_alive()
    assert not [t for t in threading.enumerate() if isinstance(t, threading.Timer)]
