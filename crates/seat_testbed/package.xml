<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>seat_testbed</name>
  <version>0.1.0</version>
  <description>
    The MR crew-seat testbed (helicopter crew seat with a magnetorheological damper, Choi and
    Wereley 2005) as ROS 2 nodes: seat_plant_node (the simulated seat, occupant and floor
    excitation) and mr_controller_node (the semi-active yield-force law), seat_foxglove_bridge
    (the seat topics live in Foxglove over its WebSocket protocol), the launch file
    seat_testbed.launch.py and its per-suspension parameter files, and the seat-testbed
    command-line tool (the paper's studies offline, and the comparison beyond them).
  </description>
  <maintainer email="seat-testbed@example.invalid">seat-testbed maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- The nodes carry their own CDR types of seat_msgs (the Rust crate in msgs/); the ROS
       interface package is a run dependency so that ros2 topic echo / ros2 bag can decode
       the seat/* topics in the same install. -->
  <exec_depend>seat_msgs</exec_depend>
  <!-- share/seat_testbed/launch/seat_testbed.launch.py -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <export>
    <build_type>ament_cargo</build_type>
  </export>
</package>
