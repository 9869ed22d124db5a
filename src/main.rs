//! The `duet` command-line program. See `duet --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
