"""The one node-process class of the Python tests: any of the project's binaries (the two nodes,
the rig bridge, the node-kit talker, the rogue commander) started as a process, its stdout JSON
event lines (`{"event": "start"|"run"|"report"|"exit"|..., ...}`) collected by a thread, its
stderr (rosout's console) in a file. Tests wait on events, never on the wording of a log line."""
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

import pytest

from .paths import BIN


def _new_file(log_dir, name):
    """log_dir/<name>.stderr, or <name>.<k>.stderr if that is taken (created exclusively, so two
    processes of one name, or two sessions sharing /tmp, never write into one file)."""
    log_dir = pathlib.Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    for k in range(1, 10_000):
        path = log_dir / (f"{name}.stderr" if k == 1 else f"{name}.{k}.stderr")
        try:
            return path, open(path, "xb")
        except FileExistsError:
            continue
    raise RuntimeError(f"no free stderr file name for {name} in {log_dir}")


class Node:
    """One process. `exe`: a path, or the name of a binary in target/release; `ros_args` go after
    `--ros-args`, `args` before it; `env` is the whole environment (testlib.pair.base_env);
    stderr goes to `log_dir`/`name`.stderr."""

    def __init__(self, exe, ros_args=(), env=None, log_dir="/tmp", name=None, args=()):
        exe = pathlib.Path(exe) if os.sep in str(exe) else BIN / exe
        self.name = name or exe.name
        self.args = [str(exe), *map(str, args)] + (["--ros-args", *map(str, ros_args)] if ros_args else [])
        self.env = dict(os.environ if env is None else env)
        self.stderr_path, self._err = _new_file(log_dir, self.name)
        self.lines = []  # parsed JSON objects, in order (a line that is not JSON: event "<not json>")
        self.raw = []  # every stdout line
        self._cv = threading.Condition()
        self.t0 = time.monotonic()
        self.ended_at = None
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=self._err, env=self.env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for raw in self.proc.stdout:
            line = raw.decode("utf-8", "replace").rstrip("\n")
            with self._cv:
                self.raw.append(line)
                try:
                    self.lines.append(json.loads(line))
                except json.JSONDecodeError:
                    self.lines.append({"event": "<not json>", "line": line})
                self._cv.notify_all()
        with self._cv:
            self._cv.notify_all()

    def events(self, event):
        """Every JSON line with this event so far."""
        with self._cv:
            return [d for d in self.lines if d.get("event") == event]

    def wait_event(self, event, timeout):
        """The first JSON line with this event, waiting up to timeout s (fails the test if none
        comes, or the process ended without one)."""
        deadline = time.monotonic() + timeout
        with self._cv:
            while True:
                hits = [d for d in self.lines if d.get("event") == event]
                if hits:
                    return hits[0]
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    break
                self._cv.wait(min(left, 0.1))
        pytest.fail(f"{self.name}: no {event!r} line within {timeout} s (exit code {self.proc.poll()})\n"
                    f"stdout: {self.raw[-5:]}\nstderr tail:\n{self.stderr_tail()}")

    def wait_stderr(self, text, timeout):
        """Waits for a log line containing text: only for what has no event (a rosout notice)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.stderr():
                return
            if self.proc.poll() is not None:
                break
            time.sleep(0.005)
        pytest.fail(f"{self.name}: stderr never said {text!r} within {timeout} s\n{self.stderr_tail()}")

    def stderr(self):
        """The whole stderr so far."""
        if not self._err.closed:
            self._err.flush()
        return self.stderr_path.read_text(errors="replace")

    def stderr_tail(self, n=15):
        """The last n lines of stderr, without RustDDS's routine "Message size" warnings."""
        lines = [x for x in self.stderr().splitlines() if "Message size" not in x]
        return "\n".join(lines[-n:])

    def wait(self, timeout):
        """Waits for the process to end by itself; returns its exit code (fails on timeout)."""
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f"{self.name}: still running after {timeout} s\n{self.stderr_tail()}")
        self._ended()
        return rc

    def _ended(self):
        # Every stdout line read (the exit/report line comes last), the end time kept.
        self._reader.join(5)
        self.ended_at = self.ended_at or time.monotonic()
        self._err.close()

    def elapsed(self):
        """Seconds from start to exit (or to now, while it runs)."""
        return (self.ended_at or time.monotonic()) - self.t0

    def signal(self, sig):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def stop(self, timeout=10, expect=0):
        """SIGTERM and wait; a process still running after timeout s is SIGKILLed. Asserts the
        exit code is `expect` (0 by default; None: any) and returns it."""
        self.signal(signal.SIGTERM)
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            rc = self.proc.returncode
            if expect is not None:
                pytest.fail(f"{self.name}: still running {timeout} s after SIGTERM (killed)\n{self.stderr_tail()}")
        self._ended()
        if expect is not None:
            assert rc == expect, f"{self.name}: exit code {rc} after SIGTERM, expected {expect}\n{self.stderr_tail()}"
        return rc

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(5)
