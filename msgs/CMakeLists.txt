cmake_minimum_required(VERSION 3.8)
project(seat_msgs)

# Cargo builds the Rust crate of the same name from this directory; colcon/ament only needs
# the interfaces below (and ignores Cargo.toml, src/ and tests/).
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
# Run.action: an action needs action_msgs (GoalInfo, GoalStatus) and unique_identifier_msgs.
find_package(action_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/SeatState.msg"
  "msg/BodyAccelerations.msg"
  "msg/YieldForceCommand.msg"
  "msg/SegmentPeak.msg"
  "msg/InjuryMeasure.msg"
  "msg/InjuryAssessment.msg"
  "action/Run.action"
  DEPENDENCIES builtin_interfaces std_msgs action_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
