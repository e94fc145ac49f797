//! `ros2 run seat_testbed seat_foxglove_bridge`: the live view in Foxglove, from its crate
//! (`seat_foxglove_bridge`).

fn main() -> std::process::ExitCode {
    seat_foxglove_bridge::main()
}
