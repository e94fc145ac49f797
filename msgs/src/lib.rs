//! # seat_msgs: the testbed's ROS 2 messages and their wire format
//!
//! This directory is two things at once:
//! - a ROS 2 interface package (`package.xml`, `CMakeLists.txt`, `msg/*.msg`) that `colcon build`
//!   turns into the usual rclcpp/rclpy types, so lab scripts, `ros2 topic echo` and rosbag2 can
//!   read the nodes' topics;
//! - this Rust crate: one serde struct per message, fields in .msg order, which RustDDS / ros2-client
//!   serialise to exactly the plain CDR (XCDR1, little endian) that ROS 2 puts on the wire.
//!
//! Sign convention (said once, for every message): displacements are positive DOWNWARD, as in
//! Choi & Wereley (2005); see `msg/SeatState.msg`.
//!
//! The .msg files are the source of truth. Each struct below is declared through `ros_message!`,
//! which also records its field list ([`desc::MsgDesc`]); the tests `tests/msg_files.rs` (parses
//! the .msg files) and `tests/rosidl_idl.rs` (runs ROS 2's own `rosidl translate --to idl`) fail on
//! any difference in field names, order, types or constants.
//!
//! Also here: [`topics`] (topic names), [`qos`] (the QoS profile of each topic), [`cdr`]
//! (encode/decode with the 4-byte encapsulation header) and [`mcap_rec::McapRecorder`] (MCAP files
//! with the ROS 2 profile).

pub mod action;
pub mod bag;
pub mod cdr;
pub mod desc;
pub mod mcap_rec;
pub mod qos;
pub mod topics;

pub use desc::{FieldType, MsgDesc, RosMsg};
pub use mcap_rec::McapRecorder;

/// The ROS type of a field: its Rust type's, or `byte` where the .msg says `byte` (one octet
/// on the wire like `uint8`, but its own type id in the REP-2011 hash).
macro_rules! ros_field_type {
    ($ty:ty) => {
        <$ty as $crate::desc::RosFieldType>::TYPE
    };
    ($ty:ty, byte) => {
        $crate::desc::FieldType::Byte
    };
}

/// Declares a message struct and its descriptor from one field list (so they cannot disagree).
macro_rules! ros_message {
  (
    $(#[$meta:meta])*
    pub struct $name:ident in $pkg:literal, definition = $def:expr, {
      $( $(#[$fmeta:meta])* pub $field:ident : $ty:ty $(as $ros:ident)?, )*
    }
    $( consts { $( $(#[$cmeta:meta])* $cname:ident : $cty:ty $(as $cros:ident)? = $cval:expr; )* } )?
  ) => {
    $(#[$meta])*
    #[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
    pub struct $name {
      $( $(#[$fmeta])* pub $field: $ty, )*
    }

    impl ros2_client::Message for $name {}

    $( impl $name { $( $(#[$cmeta])* pub const $cname: $cty = $cval; )* } )?

    impl $crate::desc::RosMsg for $name {
      fn desc() -> &'static $crate::desc::MsgDesc {
        static DESC: $crate::desc::MsgDesc = $crate::desc::MsgDesc {
          package: $pkg,
          name: stringify!($name),
          fields: &[ $( $crate::desc::FieldDesc {
            name: stringify!($field),
            ty: ros_field_type!($ty $(, $ros)?),
          }, )* ],
          constants: &[ $( $( $crate::desc::ConstDesc {
            name: stringify!($cname),
            ty: ros_field_type!($cty $(, $cros)?),
            value: stringify!($cval),
          }, )* )? ],
          definition: $def,
        };
        &DESC
      }
    }

    impl $crate::desc::RosFieldType for $name {
      const TYPE: $crate::desc::FieldType =
        $crate::desc::FieldType::Nested(<$name as $crate::desc::RosMsg>::desc);
    }
  };
}

/// The Jazzy .msg file of a standard ROS type, vendored verbatim under `msgs/ros/` (its README
/// says from where): the text rosbag2 would read from an installed ROS 2.
macro_rules! ros_msg_file {
    ($path:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/ros/", $path))
    };
}

macro_rules! seat_msg_file {
    ($file:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/msg/", $file))
    };
}

/// `builtin_interfaces` (from ROS itself; defined here because the Rust side needs the type).
pub mod builtin_interfaces {
    ros_message! {
      /// builtin_interfaces/msg/Time: `{int32 sec, uint32 nanosec}`. Kept raw (no normalisation)
      /// so that every bit pattern round-trips.
      pub struct Time in "builtin_interfaces",
        definition = ros_msg_file!("builtin_interfaces/msg/Time.msg"),
      {
        pub sec: i32,
        pub nanosec: u32,
      }
    }

    impl Time {
        /// From nanoseconds (since the epoch, or since the start of simulation); negative times get
        /// `sec` rounded down and `nanosec` in [0, 1e9), as rclcpp does.
        pub fn from_nanos(nanos: i64) -> Self {
            let (sec, nanosec) = sim_time::split(nanos);
            Time { sec, nanosec }
        }

        pub fn to_nanos(&self) -> i64 {
            self.sec as i64 * 1_000_000_000 + self.nanosec as i64
        }

        /// From seconds (simulation time of the model, f64), rounded as [`sim_time::to_nanos`].
        pub fn from_secs_f64(t: f64) -> Self {
            Self::from_nanos(sim_time::to_nanos(t))
        }

        pub fn as_secs_f64(&self) -> f64 {
            sim_time::seconds(self.sec, self.nanosec)
        }
    }

    impl From<ros2_client::builtin_interfaces::Time> for Time {
        fn from(t: ros2_client::builtin_interfaces::Time) -> Self {
            Time::from_nanos(t.to_nanos())
        }
    }

    impl From<Time> for ros2_client::builtin_interfaces::Time {
        fn from(t: Time) -> Self {
            ros2_client::builtin_interfaces::Time::from_nanos(t.to_nanos())
        }
    }
}

/// `std_msgs` (from ROS itself).
pub mod std_msgs {
    use super::builtin_interfaces::Time;

    ros_message! {
      /// std_msgs/msg/Header: `{builtin_interfaces/Time stamp, string frame_id}`.
      pub struct Header in "std_msgs",
        definition = ros_msg_file!("std_msgs/msg/Header.msg"),
      {
        pub stamp: Time,
        pub frame_id: String,
      }
    }
}

/// `rosgraph_msgs` (from ROS itself): the `/clock` message.
pub mod rosgraph_msgs {
    use super::builtin_interfaces::Time;

    ros_message! {
      /// rosgraph_msgs/msg/Clock, DDS type `rosgraph_msgs::msg::dds_::Clock_` (ros2-client's own
      /// sim-time reader uses a bare Time instead, which ROS 2 /clock publishers do not match).
      pub struct Clock in "rosgraph_msgs",
        definition = ros_msg_file!("rosgraph_msgs/msg/Clock.msg"),
      {
        pub clock: Time,
      }
    }
}

/// `geometry_msgs` (from ROS itself): what the sensor messages below are made of.
pub mod geometry_msgs {
    use super::std_msgs::Header;

    ros_message! {
      /// geometry_msgs/msg/Vector3.
      pub struct Vector3 in "geometry_msgs",
        definition = ros_msg_file!("geometry_msgs/msg/Vector3.msg"),
      {
        pub x: f64,
        pub y: f64,
        pub z: f64,
      }
    }

    ros_message! {
      /// geometry_msgs/msg/Quaternion (the .msg defaults w to 1; Rust's Default gives 0).
      pub struct Quaternion in "geometry_msgs",
        definition = ros_msg_file!("geometry_msgs/msg/Quaternion.msg"),
      {
        pub x: f64,
        pub y: f64,
        pub z: f64,
        pub w: f64,
      }
    }

    ros_message! {
      /// geometry_msgs/msg/Twist.
      pub struct Twist in "geometry_msgs",
        definition = ros_msg_file!("geometry_msgs/msg/Twist.msg"),
      {
        pub linear: Vector3,
        pub angular: Vector3,
      }
    }

    ros_message! {
      /// geometry_msgs/msg/TwistStamped.
      pub struct TwistStamped in "geometry_msgs",
        definition = ros_msg_file!("geometry_msgs/msg/TwistStamped.msg"),
      {
        pub header: Header,
        pub twist: Twist,
      }
    }
}

/// `sensor_msgs` (from ROS itself): the rig's instruments on standard topics.
pub mod sensor_msgs {
    use super::geometry_msgs::{Quaternion, Vector3};
    use super::std_msgs::Header;

    ros_message! {
      /// sensor_msgs/msg/Imu. An accelerometer alone marks orientation and angular velocity
      /// unknown (element 0 of their covariance = -1, the message's own convention).
      pub struct Imu in "sensor_msgs",
        definition = ros_msg_file!("sensor_msgs/msg/Imu.msg"),
      {
        pub header: Header,
        pub orientation: Quaternion,
        pub orientation_covariance: [f64; 9],
        pub angular_velocity: Vector3,
        pub angular_velocity_covariance: [f64; 9],
        pub linear_acceleration: Vector3,
        pub linear_acceleration_covariance: [f64; 9],
      }
    }

    ros_message! {
      /// sensor_msgs/msg/JointState: the stroke as a prismatic joint (position m, velocity m/s).
      pub struct JointState in "sensor_msgs",
        definition = ros_msg_file!("sensor_msgs/msg/JointState.msg"),
      {
        pub header: Header,
        pub name: Vec<String>,
        pub position: Vec<f64>,
        pub velocity: Vec<f64>,
        pub effort: Vec<f64>,
      }
    }
}

/// `diagnostic_msgs` (from ROS itself): health on `/diagnostics`, as ROS 2 drivers report it to
/// rqt_robot_monitor and the diagnostic aggregator.
pub mod diagnostic_msgs {
    use super::std_msgs::Header;

    ros_message! {
      /// diagnostic_msgs/msg/KeyValue.
      pub struct KeyValue in "diagnostic_msgs",
        definition = ros_msg_file!("diagnostic_msgs/msg/KeyValue.msg"),
      {
        pub key: String,
        pub value: String,
      }
    }

    ros_message! {
      /// diagnostic_msgs/msg/DiagnosticStatus (`byte level`: one byte on the wire, as u8 here).
      pub struct DiagnosticStatus in "diagnostic_msgs",
        definition = ros_msg_file!("diagnostic_msgs/msg/DiagnosticStatus.msg"),
      {
        pub level: u8 as byte,
        pub name: String,
        pub message: String,
        pub hardware_id: String,
        pub values: Vec<KeyValue>,
      }
      consts {
        OK: u8 as byte = 0;
        WARN: u8 as byte = 1;
        ERROR: u8 as byte = 2;
        STALE: u8 as byte = 3;
      }
    }

    ros_message! {
      /// diagnostic_msgs/msg/DiagnosticArray.
      pub struct DiagnosticArray in "diagnostic_msgs",
        definition = ros_msg_file!("diagnostic_msgs/msg/DiagnosticArray.msg"),
      {
        pub header: Header,
        pub status: Vec<DiagnosticStatus>,
      }
    }
}

/// `seat_msgs`: this package. Field docs repeat the .msg comments in short; the .msg files say it
/// in full.
pub mod msg {
    use super::std_msgs::Header;

    ros_message! {
      /// One plant sample: floor (excitation) and seat positions, velocities, accelerations.
      /// SI units, positive downward, from the start position.
      pub struct SeatState in "seat_msgs", definition = seat_msg_file!("SeatState.msg"), {
        /// stamp = simulation time of the sample; frame_id = "seat_base".
        pub header: Header,
        /// Plant sample counter, 0 at the start of a run.
        pub seq: u64,
        /// z0 [m], positive downward.
        pub floor_position: f64,
        /// ż0 [m/s], positive downward.
        pub floor_velocity: f64,
        /// z̈0 [m/s²], positive downward.
        pub floor_acceleration: f64,
        /// z1 [m], positive downward.
        pub seat_position: f64,
        /// ż1 [m/s], positive downward.
        pub seat_velocity: f64,
        /// z̈1 [m/s²], positive downward.
        pub seat_acceleration: f64,
      }
    }

    ros_message! {
      /// The controller's answer to one SeatState.
      pub struct YieldForceCommand in "seat_msgs", definition = seat_msg_file!("YieldForceCommand.msg"), {
        /// stamp = controller time of the computation.
        pub header: Header,
        /// `seq` of the SeatState answered.
        pub state_seq: u64,
        /// u_p clipped to [0, F_max] [N].
        pub desired_force: f64,
        /// u_pf (lagged u_p) [N]: the damper's F0.
        pub yield_force: f64,
      }
    }

    ros_message! {
      /// Absolute accelerations of seat and body segments [m/s², positive downward].
      pub struct BodyAccelerations in "seat_msgs", definition = seat_msg_file!("BodyAccelerations.msg"), {
        pub header: Header,
        /// Equals the SeatState.seq of the same sample.
        pub seq: u64,
        /// z̈1
        pub seat_acceleration: f64,
        /// z̈2
        pub pelvis_acceleration: f64,
        /// z̈3
        pub upper_torso_acceleration: f64,
        /// z̈4
        pub viscera_acceleration: f64,
        /// z̈5
        pub head_acceleration: f64,
      }
    }

    ros_message! {
      /// Peak deceleration [g] of one segment over a crash run and its time [s].
      pub struct SegmentPeak in "seat_msgs", definition = seat_msg_file!("SegmentPeak.msg"), {
        pub peak_deceleration: f64,
        pub time: f64,
      }
    }

    ros_message! {
      /// One injury measure and its thresholds.
      pub struct InjuryMeasure in "seat_msgs", definition = seat_msg_file!("InjuryMeasure.msg"), {
        /// [N], or [1] for HIC15.
        pub value: f64,
        pub moderate: f64,
        pub severe: f64,
        /// One of the LEVEL_* constants.
        pub level: u8,
      }
      consts {
        LEVEL_BELOW_MODERATE: u8 = 0;
        LEVEL_MODERATE: u8 = 1;
        LEVEL_SEVERE: u8 = 2;
      }
    }

    impl InjuryMeasure {
        /// A measure with its level computed from the thresholds (value >= threshold crosses it).
        /// A NaN value crosses no threshold: check `value.is_finite()` before trusting the level.
        pub fn judged(value: f64, moderate: f64, severe: f64) -> Self {
            let level = if value >= severe {
                Self::LEVEL_SEVERE
            } else if value >= moderate {
                Self::LEVEL_MODERATE
            } else {
                Self::LEVEL_BELOW_MODERATE
            };
            InjuryMeasure { value, moderate, severe, level }
        }
    }

    ros_message! {
      /// Injury assessment of a finished crash run (latched on `seat/injury_assessment`).
      pub struct InjuryAssessment in "seat_msgs", definition = seat_msg_file!("InjuryAssessment.msg"), {
        pub header: Header,
        /// "hydraulic" | "passive-mr" | "semi-active"
        pub suspension: String,
        /// v0 [m/s]
        pub sink_rate: f64,
        /// t_s [s]
        pub shock_duration: f64,
        pub seat: SegmentPeak,
        pub pelvis: SegmentPeak,
        pub upper_torso: SegmentPeak,
        pub viscera: SegmentPeak,
        pub head: SegmentPeak,
        pub pelvis_force: InjuryMeasure,
        pub upper_torso_compression: InjuryMeasure,
        pub upper_torso_tension: InjuryMeasure,
        pub viscera_force: InjuryMeasure,
        pub hic15: InjuryMeasure,
        /// [s]
        pub hic15_t1: f64,
        /// [s]
        pub hic15_t2: f64,
        /// max z1 - z0 [m]
        pub max_stroke: f64,
        pub end_stop_hit: bool,
        /// [s], NaN if no end-stop contact.
        pub end_stop_time: f64,
        pub commands_received: u64,
        pub commands_rejected: u64,
        pub commands_late: u64,
        pub commands_missing: u64,
        pub fallback_activations: u64,
        pub fallback_active_at_end: bool,
      }
    }
}

pub use builtin_interfaces::Time;
pub use msg::{BodyAccelerations, InjuryAssessment, InjuryMeasure, SeatState, SegmentPeak, YieldForceCommand};
pub use rosgraph_msgs::Clock;
pub use std_msgs::Header;

/// The standard ROS types the rig's sensor topics use (not pinned in [`TYPE_HASHES`]: Debian's
/// rosidl has no type-description generator to check them against).
pub fn sensor_types() -> Vec<&'static MsgDesc> {
    use desc::RosMsg as _;
    vec![
        sensor_msgs::Imu::desc(),
        sensor_msgs::JointState::desc(),
        geometry_msgs::TwistStamped::desc(),
        geometry_msgs::Twist::desc(),
        geometry_msgs::Vector3::desc(),
        geometry_msgs::Quaternion::desc(),
    ]
}

/// Descriptors of the seat_msgs package's own types, one per `msg/*.msg` file.
pub fn seat_msgs_types() -> Vec<&'static MsgDesc> {
    vec![
        SeatState::desc(),
        BodyAccelerations::desc(),
        YieldForceCommand::desc(),
        SegmentPeak::desc(),
        InjuryMeasure::desc(),
        InjuryAssessment::desc(),
    ]
}

/// Descriptors of every type the crate defines (seat_msgs plus the ROS ones it needs).
pub fn all_types() -> Vec<&'static MsgDesc> {
    let mut v = seat_msgs_types();
    v.extend([Header::desc(), Time::desc(), Clock::desc()]);
    v
}

/// REP-2011 type hashes (RIHS01) of every type, as Jazzy's rosidl computes them from the .msg
/// files. Pinned; `tests/type_hash.rs` recomputes them from the descriptors. Every endpoint
/// announces its type's hash in discovery (USER_DATA `typehash=…;`, via `RosMsg::type_name`).
pub const TYPE_HASHES: &[(&str, &str)] = &[
    ("seat_msgs/msg/SeatState", "RIHS01_8066e75f38309ce40499c6f813761f9e0bf870075b7e510a222bc6c7d062af96"),
    ("seat_msgs/msg/BodyAccelerations", "RIHS01_fc34b3ea9887b964d0cb27051809c07002ae645543d013285e3a4ff408d3d0d6"),
    ("seat_msgs/msg/YieldForceCommand", "RIHS01_61f716d0ff5af11c6fb332b71b07457148e9293d83e48101fca85b032f4a3564"),
    ("seat_msgs/msg/SegmentPeak", "RIHS01_b1f700ee4feb0d7edcef180a32c02e2a2af7012f29a298eaa839a5e551c5ce7e"),
    ("seat_msgs/msg/InjuryMeasure", "RIHS01_762753d37ab6c61e798c0ba7cb5bd86d68c810670a89d73e9a0f2a543bd2535c"),
    ("seat_msgs/msg/InjuryAssessment", "RIHS01_9f749129151a40c47cc4446ab36d76cff3705745f5df40d98973c05aafe38f46"),
    ("std_msgs/msg/Header", "RIHS01_f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01"),
    ("builtin_interfaces/msg/Time", "RIHS01_b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197"),
    ("rosgraph_msgs/msg/Clock", "RIHS01_692f7a66e93a3c83e71765d033b60349ba68023a8c689a79e48078bcb5c58564"),
];
