//! The `affgrasp` command-line tool. Exit codes: 0 success, 1 error, 2 usage, 3 no grasp found.

mod cli;

use clap::Parser;

fn main() {
    let args = cli::Cli::parse();
    if let Err(e) = cli::run(args) {
        eprintln!("{}", e.message());
        std::process::exit(e.exit_code());
    }
}
