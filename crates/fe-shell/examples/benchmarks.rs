//! Print the classic shell benchmarks (convergence tables).
//! `cargo run --release -p fe-shell --example benchmarks`
fn main() {
    use fe_shell::problems as v;
    let t = std::time::Instant::now();
    println!("{:?}", v::scordelis_lo(&[4, 8, 16]));
    println!("{:?}", v::pinched_cylinder(&[8, 16, 32]));
    println!("{:?}", v::pinched_hemisphere(&[4, 8, 16]));
    println!("{:?}", v::twisted_beam(&[1, 2, 4]));
    println!("{:?}", v::leissa_cantilever(&[4, 8, 16]));
    println!("{:.2} s", t.elapsed().as_secs_f64());
}
