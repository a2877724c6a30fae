//! The `flatwalk` command line.

fn main() {
    eprintln!("flatwalk: nothing here yet");
    std::process::exit(2);
}
