//! CARE solve times (divan). Run: `cargo bench -p suspension --bench riccati`.
//!
//! * `thesis_rig_4_state`: the quarter-car LQR of thesis eq 4.1–4.3 (n = 4, m = 1).
//! * `carex_*`: CAREX examples at the sizes of the accuracy tests (4.2, 4.3 at n = 200).

use suspension::quarter_car::QuarterCar;
use suspension::riccati::{solve_care, CareMethod, CareOptions};
use suspension::DMatrix;

fn main() {
    divan::main();
}

fn thesis_problem() -> [DMatrix<f64>; 4] {
    let car = QuarterCar::THESIS_RIG;
    let (q1, q2, r) = (10.0, 1.0, 1e-8);
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            q1 + q2,
            -q2,
            0.0,
            0.0,
            -q2,
            q2,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ],
    );
    [
        car.state_matrix(),
        car.input_matrix(),
        q,
        DMatrix::from_element(1, 1, r),
    ]
}

#[divan::bench]
fn thesis_rig_4_state(bencher: divan::Bencher) {
    let [a, b, q, r] = thesis_problem();
    let options = CareOptions::default();
    bencher.bench(|| solve_care(&a, &b, &q, &r, &options).unwrap());
}

#[divan::bench]
fn thesis_rig_4_state_kleinman(bencher: divan::Bencher) {
    let [a, b, q, r] = thesis_problem();
    let options = CareOptions {
        method: CareMethod::Kleinman,
        ..CareOptions::default()
    };
    bencher.bench(|| solve_care(&a, &b, &q, &r, &options).unwrap());
}

#[divan::bench(args = [("1.6", None), ("4.2", Some(200)), ("4.3", Some(100))], sample_count = 10, sample_size = 1)]
fn carex(bencher: divan::Bencher, (id, n): (&str, Option<usize>)) {
    let ex = suspension::riccati::carex::example(id, None, n).unwrap();
    let options = CareOptions::default();
    bencher.bench(|| solve_care(&ex.a, &ex.b, &ex.q, &ex.r, &options).unwrap());
}
