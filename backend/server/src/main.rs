//! The `taskstudio` binary: see [`taskstudio::cli`].

fn main() -> std::process::ExitCode {
    taskstudio::cli::main()
}
