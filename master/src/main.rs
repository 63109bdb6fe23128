//! Native Rust closed-loop master (being written).
fn main() {
    eprintln!("quadsim: not implemented yet");
    std::process::exit(2);
}
