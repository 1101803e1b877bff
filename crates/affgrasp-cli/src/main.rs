//! The `affgrasp` command-line tool. Exit codes: 0 success, 1 error, 2 usage, 3 no grasp found.

mod commands;

use clap::Parser;

fn main() {
    let args = commands::Cli::parse();
    if let Err(e) = commands::run(args) {
        eprintln!("{}", e.message());
        std::process::exit(e.exit_code());
    }
}
