#!/usr/bin/python3
"""REP-2011 type hashes computed independently of the Rust crate: the .msg files are parsed by
ROS 2's own parser (rosidl_adapter, Debian python3-rosidl, hence /usr/bin/python3, not the venv)
and the type description is serialised with Python's json.dumps exactly as Jazzy's
rosidl_generator_type_description does. Prints {"pkg/msg/Type": "RIHS01_..."} as JSON.

Usage: /usr/bin/python3 tests/msgs/rihs01_from_rosidl.py MSG_DIR
"""
import hashlib
import json
import pathlib
import sys

from rosidl_adapter.parser import parse_message_string

# The ROS packages seat_msgs depends on (the files ROS ships, comments left out: they do not
# enter the hash).
ROS_MSGS = {
    ("builtin_interfaces", "Time"): "int32 sec\nuint32 nanosec\n",
    ("std_msgs", "Header"): "builtin_interfaces/Time stamp\nstring frame_id\n",
    ("rosgraph_msgs", "Clock"): "builtin_interfaces/Time clock\n",
}
# type_description_interfaces/msg/FieldType ids of the .msg primitive types (char is IDL uint8).
TYPE_IDS = {"int8": 2, "uint8": 3, "char": 3, "int16": 4, "uint16": 5, "int32": 6, "uint32": 7,
            "int64": 8, "uint64": 9, "float32": 10, "float64": 11, "bool": 15, "byte": 16,
            "string": 17, "wstring": 18}


def load(msg_dir):
    specs = {}
    for (pkg, name), text in ROS_MSGS.items():
        specs[f"{pkg}/msg/{name}"] = parse_message_string(pkg, name, text)
    for f in sorted(pathlib.Path(msg_dir).glob("*.msg")):
        specs[f"seat_msgs/msg/{f.stem}"] = parse_message_string("seat_msgs", f.stem, f.read_text())
    return specs


def field_desc(f):
    t = f.type
    assert not t.is_array and t.string_upper_bound is None, f"{f.name}: arrays/bounds unsupported"
    if t.is_primitive_type():
        return {"name": f.name, "type": {"type_id": TYPE_IDS[t.type], "capacity": 0,
                                         "string_capacity": 0, "nested_type_name": ""}}
    return {"name": f.name, "type": {"type_id": 1, "capacity": 0, "string_capacity": 0,
                                     "nested_type_name": f"{t.pkg_name}/msg/{t.type}"}}


def individual(name, spec):
    return {"type_name": name, "fields": [field_desc(f) for f in spec.fields]}


def referenced(name, specs, seen=None):
    seen = set() if seen is None else seen
    for f in specs[name].fields:
        if not f.type.is_primitive_type():
            sub = f"{f.type.pkg_name}/msg/{f.type.type}"
            if sub not in seen:
                seen.add(sub)
                referenced(sub, specs, seen)
    return seen


def rihs01(name, specs):
    refs = sorted(referenced(name, specs))
    data = {"type_description": individual(name, specs[name]),
            "referenced_type_descriptions": [individual(r, specs[r]) for r in refs]}
    text = json.dumps(data, skipkeys=False, ensure_ascii=True, check_circular=True,
                      allow_nan=False, indent=None, separators=(", ", ": "), sort_keys=False)
    return "RIHS01_" + hashlib.sha256(text.encode("utf-8")).hexdigest()


def main():
    specs = load(sys.argv[1])
    print(json.dumps({name: rihs01(name, specs) for name in specs}, indent=1))


if __name__ == "__main__":
    main()
