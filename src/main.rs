fn main() {
    println!("drumline: command line not yet wired");
}
