"""rcl_interfaces/ParameterValue <-> Python values, backend-neutral (no DDS import)."""

# rcl_interfaces/msg/ParameterType constants
NOT_SET, BOOL, INTEGER, DOUBLE, STRING = 0, 1, 2, 3, 4
BYTE_ARRAY, BOOL_ARRAY, INTEGER_ARRAY, DOUBLE_ARRAY, STRING_ARRAY = 5, 6, 7, 8, 9


def fields_for(v):
    """The ParameterValue fields (type + the one value field) for a Python value."""
    if isinstance(v, bool):
        return {"type": BOOL, "bool_value": v}
    if isinstance(v, int):
        return {"type": INTEGER, "integer_value": v}
    if isinstance(v, float):
        return {"type": DOUBLE, "double_value": v}
    if isinstance(v, str):
        return {"type": STRING, "string_value": v}
    if isinstance(v, (list, tuple)):
        if all(isinstance(x, bool) for x in v):
            return {"type": BOOL_ARRAY, "bool_array_value": list(v)}
        if all(isinstance(x, int) for x in v):
            return {"type": INTEGER_ARRAY, "integer_array_value": list(v)}
        if all(isinstance(x, (int, float)) for x in v):
            return {"type": DOUBLE_ARRAY, "double_array_value": [float(x) for x in v]}
        return {"type": STRING_ARRAY, "string_array_value": [str(x) for x in v]}
    raise TypeError(f"no ROS parameter type for {v!r}")


def from_parameter_value(p):
    """rcl_interfaces/ParameterValue (Cyclone or rclpy object) -> Python value (None = NOT_SET)."""
    return {
        NOT_SET: lambda: None,
        BOOL: lambda: p.bool_value,
        INTEGER: lambda: p.integer_value,
        DOUBLE: lambda: p.double_value,
        STRING: lambda: p.string_value,
        BYTE_ARRAY: lambda: list(p.byte_array_value),
        BOOL_ARRAY: lambda: list(p.bool_array_value),
        INTEGER_ARRAY: lambda: list(p.integer_array_value),
        DOUBLE_ARRAY: lambda: list(p.double_array_value),
        STRING_ARRAY: lambda: list(p.string_array_value),
    }[p.type]()
