"""Start the real node binaries as a launch file (or launch_testing) would, and read their
JSON-lines stdout."""
import json
import os
import pathlib
import signal
import subprocess
import threading
import time

REPO = pathlib.Path(__file__).resolve().parents[3]
BIN = REPO / "target" / "release"


class NodeProcess:
    def __init__(self, exe, ros_args=(), domain_id=0, env=None, name=None, log_dir=None):
        self.exe = str(BIN / exe)
        self.name = name or exe
        self.env = dict(os.environ)
        self.env["ROS_DOMAIN_ID"] = str(domain_id)
        self.env.setdefault("ROS_DISTRO", "jazzy")
        if os.environ.get("SEAT_DRIVER_ALLOW_NETWORK") != "1":
            self.env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)  # CI: the netns is the isolation
        if env:
            self.env.update(env)
        args = [self.exe]
        if ros_args:
            args += ["--ros-args", *ros_args]
        self.args = args
        self.lines = []
        self._cv = threading.Condition()
        log_dir = pathlib.Path(log_dir or "/tmp")
        log_dir.mkdir(parents=True, exist_ok=True)
        self.stderr_path = log_dir / f"{self.name}.{domain_id}.{os.getpid()}.{id(self)}.err"
        self._err = open(self.stderr_path, "wb")
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=self._err, env=self.env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for raw in self.proc.stdout:
            try:
                obj = json.loads(raw)
            except ValueError:
                obj = {"event": "non-json", "text": raw.decode(errors="replace")}
            with self._cv:
                self.lines.append(obj)
                self._cv.notify_all()
        with self._cv:
            self._cv.notify_all()

    def wait_event(self, event, timeout):
        """The first stdout JSON line with this "event"; raises with the stderr tail on timeout."""
        end = time.monotonic() + timeout
        with self._cv:
            while True:
                for obj in self.lines:
                    if obj.get("event") == event:
                        return obj
                left = end - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    raise AssertionError(f"{self.name}: no `{event}` line within {timeout} s "
                                         f"(rc={self.proc.poll()}); stderr tail:\n{self.stderr_tail()}")
                self._cv.wait(min(left, 0.1))

    def events(self, event):
        with self._cv:
            return [o for o in self.lines if o.get("event") == event]

    def stderr_tail(self, n=15):
        try:
            return "\n".join(self.stderr_path.read_text(errors="replace").splitlines()[-n:])
        except OSError:
            return ""

    def wait(self, timeout):
        return self.proc.wait(timeout)

    def stop(self, timeout=10.0):
        """SIGTERM, then the exit code (SIGKILL if it does not exit in time)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(2.0)
        self._err.close()
        return self.proc.returncode


def plant(domain_id, *params, remaps=(), **kw):
    """seat_plant_node with -p name:=value for each "name:=value" in params."""
    args = []
    for r in remaps:
        args += ["-r", r]
    for p in params:
        args += ["-p", p]
    return NodeProcess("seat_plant_node", args, domain_id, **kw)


def controller(domain_id, *params, remaps=(), **kw):
    args = []
    for r in remaps:
        args += ["-r", r]
    for p in params:
        args += ["-p", p]
    return NodeProcess("mr_controller_node", args, domain_id, **kw)


def cli_shock(v0=6.71, suspension="semi-active"):
    out = subprocess.run([str(BIN / "seat-testbed"), "shock", "--v0", repr(v0), "--suspension", suspension,
                          "--format", "json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)["suspensions"][suspension]


def read_csv(path):
    """The plant's <suspension>.csv as {column: [float]} (floats parse back exactly)."""
    lines = pathlib.Path(path).read_text().splitlines()
    cols = lines[0].split(",")
    data = {c: [] for c in cols}
    for line in lines[1:]:
        for c, v in zip(cols, line.split(",")):
            data[c].append(float(v))
    return data
