//! The fuller run behind `soil::green_2p5d::tests::layered_2p5d_is_the_y_transform_of_the_axisymmetric`:
//! the 2.5D Green's functions of table 4.7's soil ([`roadvib::soil::green_2p5d`]) against the
//! axisymmetric ones transformed along the road
//! ([`roadvib::soil::reference::green_2p5d_by_y_transform`]), at every `k_y` from 0 to
//! 1.5 k_hi, for chosen frequencies and distances.
//!
//! Run with `cargo run --release -p roadvib --example y_transform_check [y_max_m] [f_hz,...]
//! [x_m,...]` (defaults 1400 m, 31 Hz, 8 m). Prints, per k_y, the error of ũ_xz, ũ_yz and ũ_zz
//! relative to the largest |ũ| of each component over k_y. The reference's cost grows as
//! `y_max²`: about 5 minutes per (f, x) at 1400 m on 2 cores.

use num_complex::Complex64;
use roadvib::soil::grid::PoleBand;
use roadvib::soil::reference::green_2p5d_by_y_transform;
use roadvib::soil::{green_2p5d, Green2p5dParams, LayeredKernel, SoilProfile};
use std::f64::consts::PI;

fn list(arg: Option<String>, default: f64) -> Vec<f64> {
    arg.map(|s| s.split(',').map(|v| v.parse().expect("a number")).collect())
        .unwrap_or_else(|| vec![default])
}

fn main() {
    let mut args = std::env::args().skip(1);
    let y_max_m: f64 = args.next().map_or(1400.0, |s| s.parse().expect("y_max_m"));
    let frequencies_hz = list(args.next(), 31.0);
    let distances_m = list(args.next(), 8.0);
    let kernel = LayeredKernel::new(&SoilProfile::report_table_4_7(), 0.0, 0.0).unwrap();
    for f_hz in frequencies_hz {
        let omega = Complex64::new(2.0 * PI * f_hz, 0.0);
        let k_hi = PoleBand::new(&kernel, omega).k_hi;
        let ky: Vec<f64> = (0..=12).map(|j| j as f64 * 0.125 * k_hi).collect();
        let x_max = distances_m.iter().copied().fold(0.0, f64::max) + 0.5;
        let g = green_2p5d(&kernel, &ky, omega, x_max, 0.5, &Green2p5dParams::default())
            .expect("valid request");
        for &x_target in &distances_m {
            let col = g
                .x_m
                .iter()
                .position(|x| (x - x_target).abs() <= 0.5 * g.grid.dx_m)
                .expect("x on the grid");
            let x = g.x_m[col];
            let reference =
                green_2p5d_by_y_transform(&kernel, x, &ky, omega, y_max_m).expect("valid");
            let peak: [f64; 3] = std::array::from_fn(|c| {
                reference
                    .values
                    .iter()
                    .map(|v| v[c].norm())
                    .fold(0.0, f64::max)
            });
            println!(
                "f = {f_hz} Hz, x = {x:.4} m, y_max = {y_max_m} m ({} distances):",
                reference.n_distances
            );
            for (row, want) in reference.values.iter().enumerate() {
                let got = [g.uxz[row][col], g.uyz[row][col], g.uzz[row][col]];
                let e: [f64; 3] = std::array::from_fn(|c| (got[c] - want[c]).norm() / peak[c]);
                println!(
                    "  k_y = {:.3} k_hi: {:.2e} {:.2e} {:.2e}",
                    ky[row] / k_hi,
                    e[0],
                    e[1],
                    e[2]
                );
            }
        }
    }
}
