//! The `detector` command-line program (DESIGN §5).

fn main() {
    println!("detector: nothing implemented yet");
}
