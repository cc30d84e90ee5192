"""A progress bar for long runs (tqdm), off when stderr is not a terminal,
and the Ctrl-C handling of a run."""
import os
import signal
import sys
import threading


class Progress:
    """Shows time (or step) progress with t, step, dt and energy drift."""

    def __init__(self, total, by_steps, enabled=True, stream=None):
        self.stream = stream or sys.stderr
        self.by_steps = by_steps
        self.bar = None
        if enabled and getattr(self.stream, "isatty", lambda: False)():
            try:
                from tqdm import tqdm
            except ImportError:      # a dependency, but a bar is not essential
                return
            try:
                width = os.get_terminal_size(self.stream.fileno()).columns
            except (OSError, ValueError, AttributeError):
                width = 0
            self.bar = tqdm(total=total, file=self.stream, unit="step" if by_steps else "t",
                            dynamic_ncols=width > 0, ncols=None if width > 0 else 100,
                            leave=True, bar_format="{l_bar}{bar}| {elapsed}<{remaining}{postfix}")
            self.done = 0.0

    def update(self, done, time, step, dt, drift):
        if self.bar is None:
            return
        self.bar.update(done - self.done)
        self.done = done
        self.bar.set_postfix_str(f"t={time:.4g} step={step} dt={dt:.3g} dE={drift:+.2e}",
                                 refresh=False)

    def close(self):
        if self.bar is not None:
            self.bar.close()
            self.bar = None


class StopOnInterrupt:
    """While active, the first Ctrl-C (SIGINT) or SIGTERM only asks the run
    to stop (it then writes a final snapshot and returns); a second one
    interrupts at once.  ``signum`` is the signal that asked.  Only in the
    main thread (elsewhere signals cannot be handled)."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, stream=None):
        self.requested = False
        self.signum = None
        self.stream = stream or sys.stderr
        self._old = {}

    def _handler(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        self.signum = signum
        what = "interrupted" if signum == signal.SIGINT else signal.Signals(signum).name
        print(f"\nsph: {what} - writing a final snapshot (Ctrl-C again to abort)",
              file=self.stream, flush=True)

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                self._old[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old = {}
