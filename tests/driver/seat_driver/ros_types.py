"""Cyclone DDS IdlStructs of the ROS 2 types the driver needs beyond seat_msgs: the graph's
ros_discovery_info (rmw_dds_common, Iron-and-later 16-byte Gid, as ros2-client's `jazzy`
feature) and the rcl_interfaces parameter services (request/response types as rosidl maps
them: `rcl_interfaces::srv::dds_::GetParameters_Request_`)."""
from dataclasses import dataclass, field

from cyclonedds.idl import IdlStruct
import cyclonedds.idl.types as t

from testlib.seat_types import Header, InjuryAssessment, Time  # std_msgs/Header with its Time (tests/testlib/seat_types.py)

from . import params
from .params import (NOT_SET, BOOL, INTEGER, DOUBLE, STRING, BYTE_ARRAY, BOOL_ARRAY,  # noqa: F401
                     INTEGER_ARRAY, DOUBLE_ARRAY, STRING_ARRAY)


@dataclass
class Gid(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
    data: t.array[t.uint8, 16]


@dataclass
class NodeEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::NodeEntitiesInfo_"):
    node_namespace: str
    node_name: str
    reader_gid_seq: t.sequence[Gid]
    writer_gid_seq: t.sequence[Gid]


@dataclass
class ParticipantEntitiesInfo(IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"):
    gid: Gid
    node_entities_info_seq: t.sequence[NodeEntitiesInfo]


@dataclass
class ParameterValue(IdlStruct, typename="rcl_interfaces::msg::dds_::ParameterValue_"):
    type: t.uint8 = 0
    bool_value: bool = False
    integer_value: t.int64 = 0
    double_value: t.float64 = 0.0
    string_value: str = ""
    byte_array_value: t.sequence[t.uint8] = field(default_factory=list)
    bool_array_value: t.sequence[bool] = field(default_factory=list)
    integer_array_value: t.sequence[t.int64] = field(default_factory=list)
    double_array_value: t.sequence[t.float64] = field(default_factory=list)
    string_array_value: t.sequence[str] = field(default_factory=list)


@dataclass
class Parameter(IdlStruct, typename="rcl_interfaces::msg::dds_::Parameter_"):
    name: str
    value: ParameterValue


@dataclass
class SetParametersResult(IdlStruct, typename="rcl_interfaces::msg::dds_::SetParametersResult_"):
    successful: bool
    reason: str


@dataclass
class GetParametersRequest(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Request_"):
    names: t.sequence[str]


@dataclass
class GetParametersResponse(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Response_"):
    values: t.sequence[ParameterValue]


@dataclass
class SetParametersRequest(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Request_"):
    parameters: t.sequence[Parameter]


@dataclass
class SetParametersResponse(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Response_"):
    results: t.sequence[SetParametersResult]


@dataclass
class FloatingPointRange(IdlStruct, typename="rcl_interfaces::msg::dds_::FloatingPointRange_"):
    from_value: t.float64
    to_value: t.float64
    step: t.float64


@dataclass
class IntegerRange(IdlStruct, typename="rcl_interfaces::msg::dds_::IntegerRange_"):
    from_value: t.int64
    to_value: t.int64
    step: t.uint64


@dataclass
class ParameterDescriptor(IdlStruct, typename="rcl_interfaces::msg::dds_::ParameterDescriptor_"):
    name: str
    type: t.uint8
    description: str
    additional_constraints: str
    read_only: bool
    dynamic_typing: bool
    floating_point_range: t.sequence[FloatingPointRange, 1]
    integer_range: t.sequence[IntegerRange, 1]


@dataclass
class DescribeParametersRequest(IdlStruct, typename="rcl_interfaces::srv::dds_::DescribeParameters_Request_"):
    names: t.sequence[str]


@dataclass
class DescribeParametersResponse(IdlStruct, typename="rcl_interfaces::srv::dds_::DescribeParameters_Response_"):
    descriptors: t.sequence[ParameterDescriptor]


@dataclass
class KeyValue(IdlStruct, typename="diagnostic_msgs::msg::dds_::KeyValue_"):
    key: str
    value: str


@dataclass
class DiagnosticStatus(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticStatus_"):
    level: t.uint8
    name: str
    message: str
    hardware_id: str
    values: t.sequence[KeyValue]


@dataclass
class DiagnosticArray(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticArray_"):
    header: Header
    status: t.sequence[DiagnosticStatus]


@dataclass
class TriggerRequest(IdlStruct, typename="std_srvs::srv::dds_::Trigger_Request_"):
    structure_needs_at_least_one_member: t.uint8 = 0


@dataclass
class TriggerResponse(IdlStruct, typename="std_srvs::srv::dds_::Trigger_Response_"):
    success: bool
    message: str


# rmw_cyclonedds_cpp's service wire form: a 16-byte header in the payload before the request
# (client GUID's last 8 bytes + 64-bit sequence number), see rmw_cyclonedds_cpp serdata.hpp.
@dataclass
class CycloneGetParametersRequest(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Request_"):
    guid: t.array[t.uint8, 8]
    seq_high: t.int32
    seq_low: t.uint32
    names: t.sequence[str]


@dataclass
class CycloneGetParametersResponse(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Response_"):
    guid: t.array[t.uint8, 8]
    seq_high: t.int32
    seq_low: t.uint32
    values: t.sequence[ParameterValue]


@dataclass
class CycloneTriggerRequest(IdlStruct, typename="std_srvs::srv::dds_::Trigger_Request_"):
    guid: t.array[t.uint8, 8]
    seq_high: t.int32
    seq_low: t.uint32
    structure_needs_at_least_one_member: t.uint8 = 0


@dataclass
class CycloneTriggerResponse(IdlStruct, typename="std_srvs::srv::dds_::Trigger_Response_"):
    guid: t.array[t.uint8, 8]
    seq_high: t.int32
    seq_low: t.uint32
    success: bool
    message: str


def to_parameter_value(v):
    return ParameterValue(**params.fields_for(v))


from_parameter_value = params.from_parameter_value


# --- seat_msgs/action/Run over the wire (rosidl's action mapping: the goal, result and
# feedback wrapped in the SendGoal / GetResult services and the FeedbackMessage topic; cancel
# and status are action_msgs' own), as `ros2 action send_goal` and rclpy's ActionClient send.
@dataclass
class UUID(IdlStruct, typename="unique_identifier_msgs::msg::dds_::UUID_"):
    uuid: t.array[t.uint8, 16]


@dataclass
class GoalInfo(IdlStruct, typename="action_msgs::msg::dds_::GoalInfo_"):
    goal_id: UUID
    stamp: Time


@dataclass
class GoalStatus(IdlStruct, typename="action_msgs::msg::dds_::GoalStatus_"):
    goal_info: GoalInfo
    status: t.int8


@dataclass
class GoalStatusArray(IdlStruct, typename="action_msgs::msg::dds_::GoalStatusArray_"):
    status_list: t.sequence[GoalStatus]


@dataclass
class CancelGoalRequest(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Request_"):
    goal_info: GoalInfo


@dataclass
class CancelGoalResponse(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Response_"):
    return_code: t.int8
    goals_canceling: t.sequence[GoalInfo]


@dataclass
class RunGoal(IdlStruct, typename="seat_msgs::action::dds_::Run_Goal_"):
    suspension: str = ""
    scenario: str = ""
    sink_rate: t.float64 = 0.0
    shock_duration: t.float64 = 0.0
    pulse_shape: str = ""
    occupant: str = ""
    vibration_frequency: t.float64 = 0.0
    vibration_amplitude: t.float64 = 0.0
    run_duration: t.float64 = 0.0


@dataclass
class RunResult(IdlStruct, typename="seat_msgs::action::dds_::Run_Result_"):
    assessment: InjuryAssessment
    message: str


@dataclass
class RunFeedback(IdlStruct, typename="seat_msgs::action::dds_::Run_Feedback_"):
    sim_time: t.float64
    stroke: t.float64
    peak_seat_deceleration: t.float64


@dataclass
class RunSendGoalRequest(IdlStruct, typename="seat_msgs::action::dds_::Run_SendGoal_Request_"):
    goal_id: UUID
    goal: RunGoal


@dataclass
class RunSendGoalResponse(IdlStruct, typename="seat_msgs::action::dds_::Run_SendGoal_Response_"):
    accepted: bool
    stamp: Time


@dataclass
class RunGetResultRequest(IdlStruct, typename="seat_msgs::action::dds_::Run_GetResult_Request_"):
    goal_id: UUID


@dataclass
class RunGetResultResponse(IdlStruct, typename="seat_msgs::action::dds_::Run_GetResult_Response_"):
    status: t.int8
    result: RunResult


@dataclass
class RunFeedbackMessage(IdlStruct, typename="seat_msgs::action::dds_::Run_FeedbackMessage_"):
    goal_id: UUID
    feedback: RunFeedback


# action_msgs/msg/GoalStatus constants.
STATUS_ACCEPTED, STATUS_EXECUTING, STATUS_CANCELING, STATUS_SUCCEEDED, STATUS_CANCELED, STATUS_ABORTED = 1, 2, 3, 4, 5, 6
