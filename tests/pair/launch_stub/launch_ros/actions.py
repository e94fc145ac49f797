"""Stand-in for `launch_ros.actions.Node`: keeps its arguments (the keyword-only signature of
launch_ros: executable required, package/name/namespace/parameters/remappings/ros_arguments/
arguments optional, the rest for ExecuteProcess)."""


class Node:
    def __init__(self, *, executable, package=None, name=None, namespace=None, exec_name=None,
                 parameters=None, remappings=None, ros_arguments=None, arguments=None, **kwargs):
        if package is not None:
            raise AssertionError("the stub runs executables by path or PATH only (package=None)")
        self.executable = executable
        self.name = name
        self.namespace = namespace
        self.parameters = list(parameters or [])
        self.remappings = list(remappings or [])
        self.ros_arguments = list(ros_arguments or [])
        self.arguments = list(arguments or [])
        self.kwargs = kwargs
