"""How a run reports while it goes: a progress bar in a terminal, log lines
where output is kept (nohup, CI, a batch job, ``| tee``), and the Ctrl-C
handling of a run.

``Progress`` picks by ``ProgressSettings.mode``: "auto" shows the bar when
stdout is a terminal and otherwise prints a LAMMPS-thermo-like line to
stdout every ``every_seconds`` of wall time (default 10) or every
``every_steps`` steps, plus one at the start and one at the end:

      step          t         dt      dE/E0     mean T   p-steps/s      elapsed        ETA
         0          0       0.01  +0.00e+00     0.2000           -      0:00:00          -
      1200         12       0.01  -3.12e-05     0.2004     4.8e+04      0:00:10    0:01:55

(p-steps/s: particle-steps per second since the previous line; ETA: from
the mean rate since the start.)

"bar", "log" and "none" choose one explicitly.
"""
import dataclasses
import math
import os
import signal
import sys
import threading
import time as _time

MODES = ("auto", "bar", "log", "none")


@dataclasses.dataclass(frozen=True)
class ProgressSettings:
    """mode: auto (bar in a terminal, else log lines), bar, log or none;
    every_seconds: wall time between log lines; every_steps: a log line
    every N steps instead (None: by time)."""
    mode: str = "auto"
    every_seconds: float = 10.0
    every_steps: int = None

    def __post_init__(self):
        from ..core.errors import STATUS, BadValueError
        from ..core.run_checks import fail, step_count
        if self.mode not in MODES:
            raise BadValueError(STATUS["SPH_ERR_OPTION"],
                                f"progress mode {self.mode!r}: must be one of {', '.join(MODES)}")
        if not (isinstance(self.every_seconds, (int, float)) and not
                isinstance(self.every_seconds, bool) and 0 < self.every_seconds < math.inf):
            fail("every_seconds", self.every_seconds, "a finite number of seconds > 0")
        if self.every_steps is not None and step_count(self.every_steps, "every_steps") < 1:
            fail("every_steps", self.every_steps, "a whole number >= 1")

    @classmethod
    def of(cls, progress):
        """Settings from Simulation.run's ``progress=``: True (auto), False
        or None (none), a mode name, or ProgressSettings."""
        if isinstance(progress, cls):
            return progress
        if progress is True:
            return cls()
        if progress is False or progress is None:
            return cls(mode="none")
        if isinstance(progress, str):
            return cls(mode=progress)
        from ..core.errors import STATUS, BadValueError
        raise BadValueError(STATUS["SPH_ERR_OPTION"],
                            f"progress={progress!r}: must be True, False, one of "
                            f"{', '.join(MODES)} or a ProgressSettings")


def _isatty(stream):
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):   # closed, or not a file
        return False


def _clock(seconds):
    if not math.isfinite(seconds):
        return "-"
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class LogLines:
    """Thermo-like lines: step, t, dt, dE/E0, mean T, particle-steps/s (over
    the last interval), elapsed wall time and the ETA (from the mean rate)."""

    HEADER = (f"{'step':>10} {'t':>10} {'dt':>10} {'dE/E0':>10} {'mean T':>10} "
              f"{'p-steps/s':>11} {'elapsed':>12} {'ETA':>10}")

    def __init__(self, total, by_steps, n, settings, stream, first=None, clock=None):
        self.total, self.by_steps, self.n = total, by_steps, n
        self.settings, self.stream = settings, stream
        self.clock = clock or _time.perf_counter
        self.wall0 = self.last_wall = self.clock()
        self.last_step = self.step0 = None
        self.pending = None          # the latest update not yet printed
        print(self.HEADER, file=self.stream, flush=True)
        if first is not None:
            self.step0 = self.last_step = first["step"]
            self._line(0.0, first["time"], first["step"], first["dt"], first.get("drift", 0.0),
                       first["mean_temperature"])

    def limit(self, step, n_max):
        """At most n_max steps, ending on the next multiple of every_steps."""
        every = self.settings.every_steps
        if every is None:
            return n_max
        return max(1, min(n_max, every - step % every))

    def update(self, done, time, step, dt, drift, mean_T):
        if self.step0 is None:
            self.step0 = self.last_step = step
        now = self.clock()
        every = self.settings.every_steps
        due = (step % every == 0 or step - self.last_step >= every) if every \
            else now - self.last_wall >= self.settings.every_seconds
        self.pending = (done, time, step, dt, drift, mean_T)
        if due and step != self.last_step:
            self._line(*self.pending, now=now)

    def _line(self, done, time, step, dt, drift, mean_T, now=None):
        now = self.clock() if now is None else now
        steps, wall = step - self.last_step, now - self.last_wall
        rate = f"{self.n * steps / wall:11.3g}" if steps > 0 and wall > 0 else f"{'-':>11}"
        elapsed = now - self.wall0
        eta = (self.total - done) * elapsed / done if done > 0 else math.nan
        print(f"{step:>10d} {time:>10.5g} {dt:>10.4g} {drift:>+10.2e} {mean_T:>10.4f} "
              f"{rate} {_clock(elapsed):>12} {_clock(max(eta, 0.0)):>10}",
              file=self.stream, flush=True)
        self.last_step, self.last_wall = step, now
        self.pending = None

    def close(self):
        if self.pending is not None:           # the final state, always shown
            self._line(*self.pending)


class Bar:
    """A tqdm progress bar with t, step, dt and the energy drift."""

    def __init__(self, total, by_steps, stream):
        from tqdm import tqdm
        try:
            size = os.get_terminal_size(stream.fileno())
            known = size.columns > 0 and size.lines > 0
        except (OSError, ValueError, AttributeError):
            known = False
        # a terminal that reports no size (0 x 0: some pseudo-terminals of
        # CI runners and containers) would make tqdm hide the bar entirely
        self.bar = tqdm(total=total, file=stream, unit="step" if by_steps else "t",
                        dynamic_ncols=known, ncols=None if known else 100,
                        nrows=None if known else 24, leave=True,
                        bar_format="{l_bar}{bar}| {elapsed}<{remaining}{postfix}")
        self.done = 0.0

    def limit(self, step, n_max):
        return n_max

    def update(self, done, time, step, dt, drift, mean_T):
        self.bar.update(done - self.done)
        self.done = done
        self.bar.set_postfix_str(f"t={time:.4g} step={step} dt={dt:.3g} dE={drift:+.2e}",
                                 refresh=False)

    def close(self):
        self.bar.close()


class Progress:
    """What a run shows while it goes (see the module docstring).

    total: the run's length (steps when by_steps, else simulation time);
    enabled: Simulation.run's ``progress=`` (True, False, a mode name or
    ProgressSettings); n: particles (for particle-steps/s); first: the
    diagnostics at the start (the log's first line).  stdout and stderr
    default to sys.stdout and sys.stderr: the log goes to stdout, the bar
    to stderr (to stdout when only stdout is a terminal)."""

    def __init__(self, total, by_steps, enabled=True, stream=None, n=0, first=None,
                 stdout=None):
        settings = ProgressSettings.of(enabled)
        stderr = stream or sys.stderr
        stdout = stdout or sys.stdout
        mode = settings.mode
        if mode == "auto":
            mode = "bar" if _isatty(stdout) else "log"
        self.shown = None
        if mode == "bar":
            try:
                self.shown = Bar(total, by_steps, stderr if _isatty(stderr) or
                                 not _isatty(stdout) else stdout)
            except ImportError:      # tqdm is a dependency, but a bar is not essential
                self.shown = None
        elif mode == "log":
            self.shown = LogLines(total, by_steps, n, settings, stdout, first)

    @property
    def mode(self):
        """"bar", "log" or None (nothing shown)."""
        return {Bar: "bar", LogLines: "log"}.get(type(self.shown))

    def limit(self, step, n_max):
        """The largest chunk of steps to run before the next update (log
        lines every N steps land on multiples of N)."""
        return n_max if self.shown is None else self.shown.limit(step, n_max)

    def update(self, done, time, step, dt, drift, mean_T=math.nan):
        if self.shown is not None:
            self.shown.update(done, time, step, dt, drift, mean_T)

    def close(self):
        if self.shown is not None:
            self.shown.close()
            self.shown = None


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
