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
    """While active, the first Ctrl-C only asks the run to stop (it then
    writes a final snapshot and returns); a second one interrupts at once.
    Only in the main thread (elsewhere signals cannot be handled)."""

    def __init__(self, stream=None):
        self.requested = False
        self.stream = stream or sys.stderr
        self._old = None

    def _handler(self, signum, frame):
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("\nsph: interrupted - writing a final snapshot (Ctrl-C again to abort)",
              file=self.stream, flush=True)

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self._old = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc):
        if self._old is not None:
            signal.signal(signal.SIGINT, self._old)
            self._old = None
