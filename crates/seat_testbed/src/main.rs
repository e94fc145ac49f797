//! `seat-testbed`: the command line (the code is the library's: one path for the CLI and the
//! Python module).

fn main() -> std::process::ExitCode {
    seat_testbed::cli_main()
}
