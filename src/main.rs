//! The `flatwalk` command line: `derive` (issue 2) and `plan` (issue 4).
//!
//! Each subcommand lives in its own file under `src/cli/`; this file only
//! dispatches and turns errors into a message and an exit code.

mod cli;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("derive") => cli::derive::run(&args[1..]),
        Some("plan") => cli::plan::run(&args[1..]),
        Some("-h") | Some("--help") | None => {
            println!("{}", cli::USAGE);
            Ok(())
        }
        Some(other) => Err(format!("unknown command `{other}`\n\n{}", cli::USAGE)),
    };
    if let Err(message) = result {
        eprintln!("flatwalk: {message}");
        std::process::exit(1);
    }
}
