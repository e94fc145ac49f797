"""Stand-in for `launch.actions`: records constructor arguments."""


class _Action:
    def __init__(self, *args, **kwargs):
        self.args = args
        self.kwargs = kwargs


class DeclareLaunchArgument(_Action):
    def __init__(self, name, *, default_value=None, description="", **kwargs):
        super().__init__(name, default_value=default_value, description=description, **kwargs)
        self.name = name
        self.default_value = default_value


class OpaqueFunction(_Action):
    def __init__(self, *, function, args=None, kwargs=None):
        super().__init__(function=function)
        self.function = function


class SetEnvironmentVariable(_Action):
    def __init__(self, name, value):
        super().__init__(name, value)
        self.name = name
        self.value = value


class LogInfo(_Action):
    def __init__(self, *, msg):
        super().__init__(msg=msg)


class Shutdown(_Action):
    def __init__(self, *, reason="reason not given"):
        super().__init__(reason=reason)
