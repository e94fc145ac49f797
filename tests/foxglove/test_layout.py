"""The Foxglove layout a lab opens (docs/foxglove/seat-testbed-layout.json, Studio's or
Lichtblick's "Import layout"): it parses, its panel tree and panel configs agree, and every
message path it plots or shows exists in the schemas the bridge serves, as Foxglove's own
@foxglove/rosmsg parses them (ws_live.mjs hands over the parsed definitions): topic, each field
on the way, array indices on arrays only, a number at the end of a plotted path, and only
modifiers Foxglove has. The stroke is a user script's output (z1 - z0 from /seat/state): the
fields the script reads are checked against SeatState. The control: misspelt fields and topics
are refused by the same resolver.
"""
import json
import re
import time

import pytest

from test_live_bridge import TOPICS, LiveClient
from testlib import BIN, REPO, Node, base_env, p

LAYOUT = REPO / "docs" / "foxglove" / "seat-testbed-layout.json"
NUMBERS = {"float64", "float32", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "byte", "char"}
# Scalar modifiers of Foxglove's message paths that Lichtblick (Studio 1.x's) has too.
MODIFIERS = {"negative", "abs", "derivative", "sqrt", "log", "log10"}


def load_layout():
    return json.loads(LAYOUT.read_text())


def panel_ids(node):
    """Panel ids of the layout's tree (a split: first/second; a leaf: the id)."""
    if isinstance(node, str):
        return [node]
    return panel_ids(node["first"]) + panel_ids(node["second"])


def message_paths(layout):
    """(panel, path, plotted) for every message path in the panels' configs."""
    out = []
    for pid, cfg in layout["configById"].items():
        kind = pid.split("!")[0]
        if kind == "Plot":
            out += [(pid, s["value"], True) for s in cfg["paths"]]
        elif kind in ("Table", "RawMessages"):
            out.append((pid, cfg["topicPath"], False))
        elif kind == "DiagnosticSummary":
            out.append((pid, cfg["topicToRender"], False))
        else:
            raise AssertionError(f"panel {pid}: no check for this kind")
    return out


def scripts(layout):
    """Each user script: (inputs, output topic, source)."""
    out = []
    for node in layout["userNodes"].values():
        src = node["sourceCode"]
        inputs = json.loads(re.search(r"export const inputs = (\[.*?\]);", src).group(1))
        output = re.search(r'export const output = "([^"]+)";', src).group(1)
        out.append((inputs, output, src))
    return out


def definition(defs, type_name):
    """The definition named `type_name` (std_msgs/Header or std_msgs/msg/Header alike)."""
    want = type_name.replace("/msg/", "/")
    for d in defs[1:]:
        if d.get("name", "").replace("/msg/", "/") == want:
            return d
    raise AssertionError(f"type {type_name} not in the schema")


def resolve(path, schemas):
    """The last field's type of a message path (or the topic's type for a bare topic); raises
    AssertionError naming what does not exist."""
    topic, _, rest = path.partition(".")
    assert topic in schemas, f"{path}: topic {topic} is not served"
    defs = schemas[topic]
    here, ftype = defs[0], None
    for seg in filter(None, rest.split(".")):
        if seg.startswith("@"):
            assert seg[1:] in MODIFIERS, f"{path}: modifier {seg}"
            continue
        m = re.fullmatch(r"([a-z_][a-z0-9_]*)(\[\d+\])?", seg)
        assert m, f"{path}: segment {seg!r}"
        assert here is not None, f"{path}: {seg} under a non-message field"
        field = next((f for f in here["definitions"] if f["name"] == m.group(1) and not f.get("isConstant")), None)
        assert field, f"{path}: no field {m.group(1)} in {here.get('name', topic)}"
        assert bool(m.group(2)) == bool(field.get("isArray")), f"{path}: {seg}: index and array must go together"
        ftype = field["type"]
        here = definition(defs, ftype) if field.get("isComplex") else None
    return ftype


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """The schemas the bridge advertises, as Foxglove parses them: {topic: definitions} (a bridge
    of this module's own, on a domain no other test uses)."""
    tmp = tmp_path_factory.mktemp("layout")
    br = Node(BIN / "seat_foxglove_bridge", p(port=8773), base_env(99), tmp, "bridge")
    try:
        br.wait_event("start", 15)
        client = LiveClient("ws://127.0.0.1:8773", tmp / "schemas.json")
        client.wait_subscribed()
        time.sleep(0.2)
        doc = client.result()
    finally:
        br.stop()
    assert sorted(doc["channels"]) == sorted(TOPICS)
    return {t: c["definitions"] for t, c in doc["channels"].items()}


def test_the_layout_parses_and_its_panels_agree():
    layout = load_layout()
    assert set(panel_ids(layout["layout"])) == set(layout["configById"]), "panel tree vs configs"
    kinds = {pid.split("!")[0] for pid in layout["configById"]}
    assert {"Plot", "Table"} <= kinds, kinds
    titles = " ".join(c.get("title", "") for c in layout["configById"].values()).lower()
    for what in ("deceleration", "stroke", "yield force"):
        assert what in titles, what
    assert layout["configById"]["Table!assessment"]["topicPath"] == "/seat/injury_assessment"
    # Plots on log time: the bridge and the recordings both log each message at its header stamp
    # (test_live_bridge, test_foxglove), so no panel depends on how an app reads a ROS 2 stamp.
    methods = {s["timestampMethod"] for c in layout["configById"].values() for s in c.get("paths", [])}
    assert methods == {"receiveTime"}, methods


def test_every_path_of_the_layout_exists_in_the_served_schemas(served):
    layout = load_layout()
    outputs = {}
    for inputs, output, src in scripts(layout):
        for topic in inputs:
            assert topic in served, f"script input {topic} is not served"
        # What the stroke script reads of its input, and what it returns.
        for field in set(re.findall(r"\bs\.([a-z_]+)", src)):
            resolve(f"{inputs[0]}.{field}", served)
        assert "stroke:" in src
        outputs[output] = {"stroke"}
    checked = 0
    for pid, path, plotted in message_paths(layout):
        topic, _, rest = path.partition(".")
        if topic in outputs:
            assert rest in outputs[topic], (pid, path)
            continue
        ftype = resolve(path, served)
        if plotted:
            assert ftype in NUMBERS, f"{pid}: {path} plots a {ftype}"
        checked += 1
    assert checked >= 8, checked


@pytest.mark.parametrize("path", [
    "/seat/state.seat_accel", "/seat/stat.seat_acceleration", "/seat/sensors/stroke.position",
    "/seat/state.header.stamp.secs", "/seat/state.seat_acceleration.@nagative",
])
def test_the_control_a_wrong_path_is_refused(served, path):
    with pytest.raises(AssertionError):
        resolve(path, served)
