"""seat_msgs types for Eclipse Cyclone DDS Python (an encoder nobody on this project wrote), and
the sample values ("cases") every interop and golden-byte test exchanges.

The same cases are written in Rust in msgs/src/bin/seat_msgs_interop/cases.rs; the golden-byte
tests prove the two definitions produce identical bytes.

Type names are the DDS names ROS 2 uses (`seat_msgs::msg::dds_::SeatState_`); fields in .msg
order; IDL types as rosidl maps them (float64 -> double, uint64, string, bool, uint8).
"""
from dataclasses import dataclass
import struct

from cyclonedds.idl import IdlStruct
import cyclonedds.idl.types as t


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time


@dataclass
class SeatState(IdlStruct, typename="seat_msgs::msg::dds_::SeatState_"):
    header: Header
    seq: t.uint64
    floor_position: t.float64
    floor_velocity: t.float64
    floor_acceleration: t.float64
    seat_position: t.float64
    seat_velocity: t.float64
    seat_acceleration: t.float64


@dataclass
class YieldForceCommand(IdlStruct, typename="seat_msgs::msg::dds_::YieldForceCommand_"):
    header: Header
    state_seq: t.uint64
    desired_force: t.float64
    yield_force: t.float64


@dataclass
class BodyAccelerations(IdlStruct, typename="seat_msgs::msg::dds_::BodyAccelerations_"):
    header: Header
    seq: t.uint64
    seat_acceleration: t.float64
    pelvis_acceleration: t.float64
    upper_torso_acceleration: t.float64
    viscera_acceleration: t.float64
    head_acceleration: t.float64


@dataclass
class SegmentPeak(IdlStruct, typename="seat_msgs::msg::dds_::SegmentPeak_"):
    peak_deceleration: t.float64
    time: t.float64


@dataclass
class InjuryMeasure(IdlStruct, typename="seat_msgs::msg::dds_::InjuryMeasure_"):
    value: t.float64
    moderate: t.float64
    severe: t.float64
    level: t.uint8


@dataclass
class InjuryAssessment(IdlStruct, typename="seat_msgs::msg::dds_::InjuryAssessment_"):
    header: Header
    suspension: str
    sink_rate: t.float64
    shock_duration: t.float64
    seat: SegmentPeak
    pelvis: SegmentPeak
    upper_torso: SegmentPeak
    viscera: SegmentPeak
    head: SegmentPeak
    pelvis_force: InjuryMeasure
    upper_torso_compression: InjuryMeasure
    upper_torso_tension: InjuryMeasure
    viscera_force: InjuryMeasure
    hic15: InjuryMeasure
    hic15_t1: t.float64
    hic15_t2: t.float64
    max_stroke: t.float64
    end_stop_hit: bool
    end_stop_time: t.float64
    commands_received: t.uint64
    commands_rejected: t.uint64
    commands_late: t.uint64
    commands_missing: t.uint64
    fallback_activations: t.uint64
    fallback_active_at_end: bool


#: Every type, by its ROS name's last part, in the order the tests use.
TYPES = {c.__name__: c for c in (Time, Header, Clock, SeatState, BodyAccelerations,
                                 YieldForceCommand, SegmentPeak, InjuryMeasure, InjuryAssessment)}


def f64_bits(bits: int) -> float:
    """A double with exactly this bit pattern (NaN payloads and signs survive)."""
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


NAN = float("nan")                       # 0x7ff8000000000000
NAN_PAYLOAD = f64_bits(0x7FF8DEADBEEF0001)
NEG_NAN = f64_bits(0xFFF8000000000000)
INF = float("inf")
U64_MAX = 2**64 - 1
I32_MIN, I32_MAX, U32_MAX = -2**31, 2**31 - 1, 2**32 - 1
# 5 KB-ish of multi-byte UTF-8 (2-, 3- and 4-byte sequences).
LONG_UTF8 = "seat_base/" + "Größe-座席-🚁;" * 256


def _hdr(sec, nanosec, frame_id):
    return Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id=frame_id)


def _injury(level):
    return InjuryMeasure(value=0.0, moderate=0.0, severe=0.0, level=level)


def cases():
    """{type name: [(case name, value)]}."""
    typical_hdr = _hdr(0, 61_200_000, "seat_base")
    return {
        "Time": [("typical", Time(sec=12, nanosec=345_678_901)),
                 ("awkward", Time(sec=I32_MIN, nanosec=U32_MAX))],
        "Header": [("typical", typical_hdr),
                   ("awkward", _hdr(I32_MAX, 999_999_999, LONG_UTF8))],
        "Clock": [("typical", Clock(clock=Time(sec=1, nanosec=500_000_000))),
                  ("awkward", Clock(clock=Time(sec=-1, nanosec=0)))],
        "SeatState": [
            ("typical", SeatState(header=typical_hdr, seq=612, floor_position=0.10053,
                                  floor_velocity=0.0, floor_acceleration=0.0,
                                  seat_position=0.24318, seat_velocity=-1.25,
                                  seat_acceleration=-312.75)),
            ("awkward", SeatState(header=_hdr(0, 0, ""), seq=U64_MAX, floor_position=NAN,
                                  floor_velocity=INF, floor_acceleration=-INF,
                                  seat_position=-0.0, seat_velocity=5e-324,
                                  seat_acceleration=1.7976931348623157e308)),
        ],
        "BodyAccelerations": [
            ("typical", BodyAccelerations(header=typical_hdr, seq=612, seat_acceleration=-312.75,
                                          pelvis_acceleration=-280.5,
                                          upper_torso_acceleration=-190.25,
                                          viscera_acceleration=-150.125,
                                          head_acceleration=-120.0625)),
            ("awkward", BodyAccelerations(header=_hdr(-7, 1, LONG_UTF8), seq=0,
                                          seat_acceleration=NAN_PAYLOAD,
                                          pelvis_acceleration=NEG_NAN,
                                          upper_torso_acceleration=-1.7976931348623157e308,
                                          viscera_acceleration=-0.0,
                                          head_acceleration=1e-310)),
        ],
        "YieldForceCommand": [
            ("typical", YieldForceCommand(header=typical_hdr, state_seq=612, desired_force=1500.0,
                                          yield_force=1397.3154)),
            ("awkward", YieldForceCommand(header=_hdr(0, 1, "x"), state_seq=U64_MAX - 1,
                                          desired_force=-0.0, yield_force=NAN)),
        ],
        "SegmentPeak": [("typical", SegmentPeak(peak_deceleration=28.51, time=0.0612)),
                        ("awkward", SegmentPeak(peak_deceleration=INF, time=NAN))],
        "InjuryMeasure": [
            ("typical", InjuryMeasure(value=3123.5, moderate=3800.0, severe=10000.0, level=0)),
            ("awkward", InjuryMeasure(value=NAN, moderate=-INF, severe=INF, level=255)),
        ],
        "InjuryAssessment": [
            ("typical", InjuryAssessment(
                header=_hdr(0, 200_000_000, "seat_base"), suspension="semi_active_mr",
                sink_rate=6.71, shock_duration=0.03,
                seat=SegmentPeak(peak_deceleration=31.2, time=0.0601),
                pelvis=SegmentPeak(peak_deceleration=22.4, time=0.0623),
                upper_torso=SegmentPeak(peak_deceleration=18.1, time=0.0655),
                viscera=SegmentPeak(peak_deceleration=16.0, time=0.0671),
                head=SegmentPeak(peak_deceleration=14.2, time=0.0702),
                pelvis_force=InjuryMeasure(value=3380.0, moderate=3800.0, severe=10000.0, level=0),
                upper_torso_compression=InjuryMeasure(value=4100.0, moderate=4000.0,
                                                      severe=7400.0, level=1),
                upper_torso_tension=InjuryMeasure(value=900.0, moderate=1600.0, severe=3300.0,
                                                  level=0),
                viscera_force=InjuryMeasure(value=2600.0, moderate=1000.0, severe=2500.0,
                                            level=2),
                hic15=InjuryMeasure(value=87.5, moderate=700.0, severe=1000.0, level=0),
                hic15_t1=0.0581, hic15_t2=0.0731, max_stroke=0.0503, end_stop_hit=True,
                end_stop_time=0.0577, commands_received=200, commands_rejected=1,
                commands_late=2, commands_missing=3, fallback_activations=1,
                fallback_active_at_end=False)),
            ("awkward", InjuryAssessment(
                header=_hdr(I32_MIN, U32_MAX, LONG_UTF8), suspension="passive_mr/" + LONG_UTF8,
                sink_rate=-0.0, shock_duration=INF,
                seat=SegmentPeak(peak_deceleration=NAN, time=NEG_NAN),
                pelvis=SegmentPeak(peak_deceleration=-INF, time=5e-324),
                upper_torso=SegmentPeak(peak_deceleration=NAN_PAYLOAD, time=-0.0),
                viscera=SegmentPeak(peak_deceleration=0.0, time=0.0),
                head=SegmentPeak(peak_deceleration=1.7976931348623157e308, time=-1e-310),
                pelvis_force=_injury(0), upper_torso_compression=_injury(1),
                upper_torso_tension=_injury(2), viscera_force=_injury(255),
                hic15=InjuryMeasure(value=NAN, moderate=INF, severe=-INF, level=7),
                hic15_t1=NAN, hic15_t2=-INF, max_stroke=-0.0, end_stop_hit=False,
                end_stop_time=NAN, commands_received=U64_MAX, commands_rejected=0,
                commands_late=U64_MAX - 1, commands_missing=1, fallback_activations=2**63,
                fallback_active_at_end=True)),
        ],
    }


def encode(msg) -> bytes:
    """Cyclone's plain CDR (XCDR1), little endian, with the 4-byte encapsulation header."""
    from cyclonedds.idl._support import Endianness
    return msg.serialize(endianness=Endianness.Little, use_version_2=False)
