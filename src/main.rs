//! The `cindy` command: a thin shell over [`cindy::cli`].

fn main() -> std::process::ExitCode {
    cindy::cli::main()
}
