//! The `affgrasp` command-line tool. Exit codes: 0 success, 1 error, 2 usage, 3 no grasp found.

mod commands;

use clap::Parser;

fn main() {
    let args = commands::Cli::parse();
    match commands::run(args) {
        Ok(()) => {}
        // The reader went away (`affgrasp … | head`): nothing more to say to anyone.
        Err(commands::CliError::Stdout(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => {}
        Err(e) => {
            eprintln!("{}", e.message());
            std::process::exit(e.exit_code());
        }
    }
}
