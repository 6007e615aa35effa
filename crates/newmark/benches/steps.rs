//! Steps-per-second benchmarks (filled in below).
fn main() {}
