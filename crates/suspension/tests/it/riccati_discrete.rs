//! The DARE solver: its defining equation, closed forms, a second algorithm (Hewer's
//! iteration against the doubling algorithm), and the DAREX benchmark collection against
//! scipy's `solve_discrete_are`.

use suspension::riccati::discrete::{
    dare_residual, solve_dare, DareError, DareMethod, DareOptions,
};
use suspension::DMatrix;

fn m(rows: usize, cols: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, v)
}

/// The residual recomputed here from the equation as written, with an explicit inverse.
fn residual_here(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> DMatrix<f64> {
    let rx = r + b.transpose() * x * b;
    let inv = rx.try_inverse().unwrap();
    let c = a.transpose() * x * b + s;
    a.transpose() * x * a - x - &c * inv * c.transpose() + q
}

/// One DAREX example (Benner, Laub & Mehrmann, "A collection of benchmark examples for the
/// numerical solution of algebraic Riccati equations II: discrete-time case", TU
/// Chemnitz-Zwickau SPC 95_23, 1995; the MATLAB generator `darex.m`), as (A, B, Q, R, N).
struct Example {
    number: u32,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    s: DMatrix<f64>,
    /// X from scipy 1.17.1 `scipy.linalg.solve_discrete_are(A, B, Q, R, s=N)` (QZ of the
    /// extended symplectic pencil), row-major, printed with 17 significant digits
    /// (computed 2026-12-22 for this test).
    scipy_x: Vec<f64>,
}

fn examples() -> Vec<Example> {
    vec![
        Example {
            number: 1,
            a: m(2, 2, &[4.0, 3.0, -4.5, -3.5]),
            b: m(2, 1, &[1.0, -1.0]),
            q: m(2, 2, &[9.0, 6.0, 6.0, 4.0]),
            r: m(1, 1, &[1.0]),
            s: m(2, 1, &[0.0, 0.0]),
            scipy_x: vec![
                14.562305898749043,
                9.708203932499359,
                9.708203932499359,
                6.47213595499957,
            ],
        },
        Example {
            number: 2,
            a: m(2, 2, &[0.9512, 0.0, 0.0, 0.9048]),
            b: m(2, 2, &[4.877, 4.877, -1.1895, 3.569]),
            q: m(2, 2, &[0.005, 0.0, 0.0, 0.02]),
            r: m(2, 2, &[0.3333333333333333, 0.0, 0.0, 3.0]),
            s: m(2, 2, &[0.0, 0.0, 0.0, 0.0]),
            scipy_x: vec![
                0.01045908232097008,
                0.003224644477419535,
                0.003224644477419535,
                0.050397741135642826,
            ],
        },
        Example {
            number: 3,
            a: m(2, 2, &[2.0, -1.0, 1.0, 0.0]),
            b: m(2, 1, &[1.0, 0.0]),
            q: m(2, 2, &[0.0, 0.0, 0.0, 1.0]),
            r: m(1, 1, &[0.0]),
            s: m(2, 1, &[0.0, 0.0]),
            scipy_x: vec![1.0, 0.0, 0.0, 1.0],
        },
        Example {
            number: 4,
            a: m(2, 2, &[0.0, 1.0, 0.0, -1.0]),
            b: m(2, 2, &[1.0, 0.0, 2.0, 1.0]),
            q: m(
                2,
                2,
                &[
                    -0.36363636363636365,
                    -0.36363636363636365,
                    -0.36363636363636365,
                    0.6363636363636364,
                ],
            ),
            r: m(2, 2, &[9.0, 3.0, 3.0, 1.0]),
            s: m(2, 2, &[3.0, 1.0, -1.0, 7.0]),
            scipy_x: vec![
                -1.402134124423919,
                13.056866399158112,
                13.056866399158112,
                -125.6364927952907,
            ],
        },
        Example {
            number: 6,
            a: m(
                4,
                4,
                &[
                    0.998, 0.067, 0.0, 0.0, -0.067, 0.998, 0.0, 0.0, 0.0, 0.0, 0.998, 0.153, 0.0,
                    0.0, -0.153, 0.998,
                ],
            ),
            b: m(
                4,
                2,
                &[0.0033, 0.02, 0.1, -0.0007, 0.04, 0.0073, -0.0028, 0.1],
            ),
            q: m(
                4,
                4,
                &[
                    1.87, 0.0, 0.0, -0.244, 0.0, 0.744, 0.205, 0.0, 0.0, 0.205, 0.589, 0.0, -0.244,
                    0.0, 0.0, 1.048,
                ],
            ),
            r: m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            s: m(4, 2, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            scipy_x: vec![
                31.505785826381878,
                7.766641129705979,
                2.459942382594936,
                -3.2971420307096793,
                7.766641129705979,
                13.986384730901358,
                -0.4704621736393648,
                -2.362018279992587,
                2.459942382594936,
                -0.4704621736393648,
                15.606581177307321,
                1.7597599314617878,
                -3.2971420307096793,
                -2.362018279992587,
                1.7597599314617878,
                14.722713925795714,
            ],
        },
        Example {
            number: 7,
            a: m(
                4,
                4,
                &[
                    0.98475, -0.079903, 0.0009054, -0.0010765, 0.041588, 0.99899, -0.035855,
                    0.012684, -0.54662, 0.044916, -0.32991, 0.19318, 2.6624, -0.10045, -0.92455,
                    -0.26325,
                ],
            ),
            b: m(
                4,
                2,
                &[
                    0.0037112,
                    0.0007361,
                    -0.087051,
                    9.3411e-06,
                    -1.19844,
                    -0.00041378,
                    -3.1927,
                    0.00092535,
                ],
            ),
            q: m(
                4,
                4,
                &[
                    0.01, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0,
                    0.01,
                ],
            ),
            r: m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            s: m(4, 2, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            scipy_x: vec![
                1.845992877547813,
                -0.05618785962000765,
                -0.011141277119025607,
                -0.010550940408706444,
                -0.05618785962000765,
                2.0479298684468854,
                -0.059431197810690034,
                0.012336459602174905,
                -0.011141277119025607,
                -0.059431197810690034,
                0.022799682921292745,
                0.0008085024605428896,
                -0.010550940408706444,
                0.012336459602174905,
                0.0008085024605428896,
                0.011514128729881912,
            ],
        },
        Example {
            number: 9,
            a: m(
                5,
                5,
                &[
                    0.95407,
                    0.019643,
                    0.0035970000000000004,
                    0.000673,
                    0.00019,
                    0.40848999999999996,
                    0.41317000000000004,
                    0.16084,
                    0.044679,
                    0.011971,
                    0.12217000000000001,
                    0.26326,
                    0.36149000000000003,
                    0.1593,
                    0.12383,
                    0.041117999999999995,
                    0.12858,
                    0.27209,
                    0.21442,
                    0.40976,
                    0.0013050000000000002,
                    0.005808,
                    0.01875,
                    0.036162,
                    0.9428000000000001,
                ],
            ),
            b: m(
                5,
                2,
                &[
                    0.00043400000000000003,
                    -0.00012200000000000001,
                    0.026606,
                    -0.010452999999999999,
                    0.03753,
                    -0.055099999999999996,
                    0.036076000000000004,
                    -0.066,
                    0.0046170000000000004,
                    -0.009148,
                ],
            ),
            q: m(
                5,
                5,
                &[
                    1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
                ],
            ),
            r: m(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            s: m(5, 2, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            scipy_x: vec![
                60.45637866785544,
                4.672669320499212,
                3.391010077550034,
                2.1834420695467287,
                24.049867925874615,
                4.672669320499212,
                1.8006047688365012,
                0.6433068766045222,
                0.36858215729151844,
                2.810035381375669,
                3.391010077550034,
                0.6433068766045222,
                1.6172062566979997,
                0.3737856416980186,
                2.6856085994831753,
                2.1834420695467287,
                0.36858215729151844,
                0.3737856416980186,
                1.2460830576163682,
                2.05686888886396,
                24.049867925874615,
                2.810035381375669,
                2.6856085994831753,
                2.05686888886396,
                27.429360377605764,
            ],
        },
        Example {
            number: 10,
            a: m(
                6,
                6,
                &[
                    0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0,
                ],
            ),
            b: m(
                6,
                2,
                &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            ),
            q: m(
                6,
                6,
                &[
                    1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0,
                ],
            ),
            r: m(2, 2, &[3.0, 0.0, 0.0, 1.0]),
            s: m(
                6,
                2,
                &[1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0],
            ),
            scipy_x: vec![
                0.776931379296969,
                0.8104571275809402,
                -0.15036706210195017,
                -0.2230686207030312,
                0.25659436898700194,
                -0.00211517733157595,
                0.8104571275809402,
                1.61587355429061,
                0.6829296438866106,
                -0.18954287241906054,
                -0.005040700871269904,
                0.25409539930133607,
                -0.15036706210195017,
                0.6829296438866106,
                1.4856347053076144,
                -0.15036706210195092,
                -0.016336231909489293,
                0.07782718113799943,
                -0.2230686207030312,
                -0.18954287241906054,
                -0.15036706210195092,
                0.7769313792969692,
                -0.7434056310129982,
                -0.0021151773315763677,
                0.25659436898700194,
                -0.005040700871269904,
                -0.016336231909489293,
                -0.7434056310129982,
                1.4817705611547263,
                -0.7416742460355119,
                -0.00211517733157595,
                0.25409539930133607,
                0.07782718113799943,
                -0.0021151773315763677,
                -0.7416742460355119,
                1.235707250512302,
            ],
        },
        Example {
            number: 11,
            a: m(
                9,
                9,
                &[
                    0.8701000000000001,
                    0.135,
                    0.01159,
                    0.0005013999999999999,
                    -0.03722,
                    0.0003484,
                    0.0,
                    0.004242,
                    0.007249,
                    0.07654999999999999,
                    0.8974,
                    0.01272,
                    0.0005504,
                    -0.040159999999999994,
                    0.00037430000000000005,
                    0.0,
                    0.00453,
                    0.007499,
                    -0.1272,
                    0.3575,
                    0.8170000000000001,
                    0.0014550000000000001,
                    -0.1028,
                    0.000987,
                    0.0,
                    0.01185,
                    0.01872,
                    -0.3635,
                    0.6339,
                    0.07491,
                    0.7966000000000001,
                    -0.2735,
                    0.002653,
                    0.0,
                    0.03172,
                    0.04882,
                    -0.96,
                    1.6459000000000001,
                    -0.12890000000000001,
                    -0.005597,
                    0.07142,
                    0.007108,
                    0.0,
                    0.08452,
                    0.1259,
                    -0.6644,
                    0.11295999999999999,
                    -0.08889,
                    -0.0038540000000000002,
                    0.08447,
                    0.0136,
                    0.0,
                    0.1443,
                    0.1016,
                    -0.4102,
                    0.6930000000000001,
                    -0.05471,
                    -0.002371,
                    0.06649,
                    0.012490000000000001,
                    0.00010630000000000001,
                    0.09997,
                    0.06967000000000001,
                    -0.1799,
                    0.30169999999999997,
                    -0.02393,
                    -0.001035,
                    0.060590000000000005,
                    0.02216,
                    0.0,
                    0.2139,
                    0.03554,
                    -0.3451,
                    0.5804,
                    -0.04596,
                    -0.0019890000000000003,
                    0.1056,
                    0.01986,
                    0.0,
                    0.2191,
                    0.2152,
                ],
            ),
            b: m(
                9,
                3,
                &[
                    0.000476,
                    -5.7010000000000005e-05,
                    -0.008368,
                    8.790000000000001e-05,
                    -0.0004773,
                    -0.000273,
                    0.0001482,
                    -0.001312,
                    0.0008876,
                    0.00038920000000000003,
                    -0.0035130000000000005,
                    0.00248,
                    0.001034,
                    -0.009275,
                    0.00668,
                    0.0007203000000000001,
                    -0.006159,
                    0.0038340000000000006,
                    0.0004454,
                    -0.003683,
                    0.002029,
                    0.00019710000000000002,
                    -0.001554,
                    0.0006937000000000001,
                    0.0003773,
                    -0.0030280000000000003,
                    0.001469,
                ],
            ),
            q: m(
                9,
                9,
                &[
                    50.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 50.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0,
                ],
            ),
            r: m(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
            s: m(
                9,
                3,
                &[
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                ],
            ),
            scipy_x: vec![
                519.422125688944,
                1.7093107843086366,
                59.79432384055661,
                2.6730739405916335,
                -31.392865592874895,
                -0.46906452617728595,
                9.367506770274758e-17,
                -5.262303530043686,
                -5.771470675867318,
                1.7093107843086366,
                606.2940897214004,
                2.6906043422891,
                0.1396884300816867,
                -16.37843829943927,
                1.2779657048731528,
                2.42861286636753e-16,
                14.343070246030324,
                16.452150829555556,
                59.79432384055661,
                2.6906043422891,
                9.46629579402395,
                0.42505132823683606,
                -4.432630359795224,
                -0.06624244803681245,
                8.326672684688674e-17,
                -0.7428328837056477,
                -0.8137995705763845,
                2.6730739405916335,
                0.1396884300816867,
                0.42505132823683606,
                0.019092547607619584,
                -0.19841428525807425,
                -0.0028773557838566045,
                -5.571443913859886e-17,
                -0.03223847972799358,
                -0.03510539813076599,
                -31.392865592874895,
                -16.37843829943927,
                -4.432630359795224,
                -0.19841428525807425,
                52.79880715843821,
                0.011183639267359121,
                1.1584700213007615e-16,
                0.1410747036387545,
                0.24059659554777457,
                -0.46906452617728595,
                1.2779657048731528,
                -0.06624244803681245,
                -0.0028773557838566045,
                0.011183639267359121,
                0.0041855087295188725,
                -2.9002408113987244e-18,
                0.047634473438793144,
                0.058350233404021165,
                9.367506770274758e-17,
                2.42861286636753e-16,
                8.326672684688674e-17,
                -5.571443913859886e-17,
                1.1584700213007615e-16,
                -2.9002408113987244e-18,
                0.0,
                -1.9081958235744878e-16,
                3.968179951296946e-17,
                -5.262303530043686,
                14.343070246030324,
                -0.7428328837056477,
                -0.03223847972799358,
                0.1410747036387545,
                0.047634473438793144,
                -1.9081958235744878e-16,
                0.5438180536962625,
                0.6767021988094357,
                -5.771470675867318,
                16.452150829555556,
                -0.8137995705763845,
                -0.03510539813076599,
                0.24059659554777457,
                0.058350233404021165,
                3.968179951296946e-17,
                0.6767021988094357,
                0.9074537095327357,
            ],
        },
    ]
}

#[test]
fn darex_examples_match_scipy_and_satisfy_the_equation() {
    for ex in examples() {
        let n = ex.a.nrows();
        let scipy = DMatrix::from_row_slice(n, n, &ex.scipy_x);
        let s = solve_dare(
            &ex.a,
            &ex.b,
            &ex.q,
            &ex.r,
            Some(&ex.s),
            &DareOptions::default(),
        )
        .unwrap_or_else(|e| panic!("example {}: {e}", ex.number));
        // The defining equation, recomputed here with an explicit inverse. Newton
        // refinement leaves a backward error of a few rounding units; example 4, whose
        // R + BᵀXB is indefinite (the quadratic term by LU, not as WᵀW, and ‖X‖ = 127
        // against entries of 1 in the data), 5e−14.
        let res = residual_here(&ex.a, &ex.b, &ex.q, &ex.r, &ex.s, &s.x);
        let tol = if ex.number == 4 { 1e-13 } else { 2e-15 };
        assert!(
            res.norm() <= tol * s.x.norm(),
            "example {}: {:e}",
            ex.number,
            res.norm()
        );
        assert!(s.diagnostics.backward_error <= tol, "example {}", ex.number);
        // scipy's QZ solution has relative residuals up to 1.8e−14 (example 4) and the
        // condition numbers here are below 3, so both agree to 1e−13.
        let diff = (&s.x - &scipy).norm() / scipy.norm();
        assert!(diff <= 1e-13, "example {}: {diff:e}", ex.number);
        // Stabilising: every closed-loop pole inside the unit circle, recomputed here.
        let gain = &s.gain;
        let acl = &ex.a - &ex.b * gain;
        let rho = acl
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        assert!(rho < 1.0 && (rho - s.diagnostics.spectral_radius).abs() < 1e-12);
        assert_eq!(s.x, s.x.transpose());
        // The library's residual is the same equation.
        let lib = dare_residual(&ex.a, &ex.b, &ex.q, &ex.r, Some(&ex.s), &s.x).unwrap();
        assert!((&lib - &res).norm() <= 1e-13 * s.x.norm().max(1.0));
    }
}

#[test]
fn closed_forms_of_the_collection() {
    let opts = DareOptions::default();
    // Scalar x[k+1] = x + u, q = r = 1: x² − x − 1 = 0, X = φ (the golden ratio).
    let one = m(1, 1, &[1.0]);
    let s = solve_dare(&one, &one, &one, &one, None, &opts).unwrap();
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    assert!((s.x[(0, 0)] - phi).abs() <= 2.0 * f64::EPSILON * phi);
    // The Stein separation of the scalar closed loop a_c = 1/φ² is 1 − a_c².
    let ac = 1.0 / (phi * phi);
    assert!((s.diagnostics.stein_separation.unwrap() - (1.0 - ac * ac)).abs() < 1e-15);
    // DAREX 1: X = φ·Q (rank one, so its 2-norm condition is infinite).
    let ex1 = &examples()[0];
    let s = solve_dare(&ex1.a, &ex1.b, &ex1.q, &ex1.r, None, &opts).unwrap();
    assert!((&s.x - &ex1.q * phi).norm() <= 4.0 * f64::EPSILON * s.x.norm());
    // DAREX 5: X = [1 2; 2 2 + √5].
    let a = m(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = m(2, 1, &[0.0, 1.0]);
    let q = m(2, 2, &[1.0, 2.0, 2.0, 4.0]);
    let s = solve_dare(&a, &b, &q, &one, None, &opts).unwrap();
    let exact = m(2, 2, &[1.0, 2.0, 2.0, 2.0 + 5f64.sqrt()]);
    assert!((&s.x - &exact).norm() <= 4.0 * f64::EPSILON * exact.norm());
    // DAREX 12 (d = 1e6, a badly scaled A): X = diag(1, 1 + d²), to the rounding of 1e12.
    let d = 1e6;
    let a = m(2, 2, &[0.0, d, 0.0, 0.0]);
    let s = solve_dare(&a, &b, &DMatrix::identity(2, 2), &one, None, &opts).unwrap();
    assert!((s.x[(0, 0)] - 1.0).abs() < 1e-12 && (s.x[(1, 1)] / (1.0 + d * d) - 1.0).abs() < 1e-15);
    assert!(s.x[(0, 1)].abs() < 1e-9);
    // DAREX 13 (d = 1e6): X = d·U diag(1, φ, (9 + √85)/2) U, U = I − (2/3)·ones.
    let u = DMatrix::identity(3, 3) - DMatrix::from_element(3, 3, 2.0 / 3.0);
    let a =
        &u * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[0.0, 1.0, 3.0])) * &u;
    let dd = DMatrix::identity(3, 3) * d;
    let s = solve_dare(&a, &DMatrix::identity(3, 3), &dd, &dd, None, &opts).unwrap();
    let diag = nalgebra::DVector::from_column_slice(&[1.0, phi, (9.0 + 85f64.sqrt()) / 2.0]);
    let exact = &u * DMatrix::from_diagonal(&diag) * &u * d;
    assert!((&s.x - &exact).norm() <= 1e-15 * exact.norm() * 8.0);
    // DAREX 14 (τ = 1e8, D = K = 1, r = 0.25): nearly singular, α = 1 − 1e−8 (a pole at
    // the unit circle's edge); X = I except X11 from the quadratic.
    let tau = 1e8;
    let (alpha, beta, r) = (1.0 - 1.0 / tau, 1.0 / tau, 0.25);
    let mut a = DMatrix::zeros(4, 4);
    a[(0, 0)] = alpha;
    for i in 1..4 {
        a[(i, i - 1)] = 1.0;
    }
    let b = m(4, 1, &[beta, 0.0, 0.0, 0.0]);
    let mut q = DMatrix::zeros(4, 4);
    q[(3, 3)] = 1.0;
    let s = solve_dare(&a, &b, &q, &m(1, 1, &[r]), None, &opts).unwrap();
    let dd = (alpha + 1.0) * (alpha - 1.0);
    let ddd = r * tau * tau;
    let x11 = ddd * dd / 2.0 + 0.5 + (0.25 * (ddd * dd + 1.0).powi(2) + ddd).sqrt();
    assert!(
        (s.x[(0, 0)] / x11 - 1.0).abs() < 1e-9,
        "{} {x11}",
        s.x[(0, 0)]
    );
    for i in 1..4 {
        assert!((s.x[(i, i)] - 1.0).abs() < 1e-9 * x11);
    }
    // DAREX 15 (n = 40): the shift register with X = diag(1, …, n).
    let n = 40;
    let a = DMatrix::from_fn(n, n, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    let s = solve_dare(&a, &b, &DMatrix::identity(n, n), &one, None, &opts).unwrap();
    let exact = DMatrix::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
    assert!((&s.x - &exact).norm() <= 64.0 * f64::EPSILON * exact.norm());
    assert!(s.diagnostics.stein_separation.is_none());
}

#[test]
fn hewer_iteration_agrees_with_the_doubling_algorithm() {
    // A second algorithm: Newton's method on the DARE from a stabilising gain, each step a
    // Stein solve, without any refinement, against the doubling algorithm's result.
    for ex in examples().into_iter().filter(|e| e.number != 4) {
        let doubling = solve_dare(
            &ex.a,
            &ex.b,
            &ex.q,
            &ex.r,
            Some(&ex.s),
            &DareOptions::default(),
        )
        .unwrap();
        let hewer = solve_dare(
            &ex.a,
            &ex.b,
            &ex.q,
            &ex.r,
            Some(&ex.s),
            &DareOptions {
                method: DareMethod::Hewer,
                max_refinement_steps: 0,
                ..DareOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("example {}: {e}", ex.number));
        let diff = (&hewer.x - &doubling.x).norm() / doubling.x.norm();
        // Both at residuals of ~1e−16 with condition numbers below 3.
        assert!(diff < 1e-13, "example {}: {diff:e}", ex.number);
        assert_eq!(hewer.diagnostics.refinement_steps, 0);
    }
    // A user's initial gain that does not stabilise is refused by name.
    let one = m(1, 1, &[1.0]);
    let e = solve_dare(
        &m(1, 1, &[2.0]),
        &one,
        &one,
        &one,
        None,
        &DareOptions {
            method: DareMethod::Hewer,
            initial_gain: Some(m(1, 1, &[0.5])),
            ..DareOptions::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e,
        DareError::InitialGainNotStabilising {
            spectral_radius: 1.5
        }
    );
}

#[test]
fn unusable_data_are_typed_errors() {
    let one = m(1, 1, &[1.0]);
    let opts = DareOptions::default();
    // An unstable mode the input does not reach: not stabilisable (|z| = 2).
    let a = m(2, 2, &[2.0, 0.0, 0.0, 0.5]);
    let b = m(2, 1, &[0.0, 1.0]);
    let e = solve_dare(&a, &b, &DMatrix::identity(2, 2), &one, None, &opts).unwrap_err();
    assert!(
        matches!(e, DareError::NotStabilisable { modulus, .. } if (modulus - 2.0).abs() < 1e-15),
        "{e}"
    );
    // A unit-circle mode unseen by Q: no stabilising solution (the closed loop keeps it).
    let a = m(2, 2, &[1.0, 0.0, 0.0, 0.5]);
    let b = m(2, 1, &[1.0, 1.0]);
    let q = m(2, 2, &[0.0, 0.0, 0.0, 1.0]);
    let e = solve_dare(&a, &b, &q, &one, None, &opts).unwrap_err();
    assert!(matches!(e, DareError::NoConvergence { .. }), "{e}");
    // Non-finite, wrong shape, asymmetric, negative R.
    let e = solve_dare(&m(1, 1, &[f64::NAN]), &one, &one, &one, None, &opts).unwrap_err();
    assert!(matches!(e, DareError::NonFinite { matrix: "A", .. }));
    let e = solve_dare(&one, &m(2, 1, &[1.0, 1.0]), &one, &one, None, &opts).unwrap_err();
    assert!(matches!(
        e,
        DareError::DimensionMismatch { matrix: "B", .. }
    ));
    let e = solve_dare(&one, &one, &one, &one, Some(&m(2, 1, &[0.0, 0.0])), &opts).unwrap_err();
    assert!(matches!(
        e,
        DareError::DimensionMismatch { matrix: "N", .. }
    ));
    let e = solve_dare(
        &DMatrix::identity(2, 2),
        &DMatrix::identity(2, 2),
        &m(2, 2, &[1.0, 0.5, 0.0, 1.0]),
        &DMatrix::identity(2, 2),
        None,
        &opts,
    )
    .unwrap_err();
    assert!(matches!(e, DareError::NotSymmetric { matrix: "Q", .. }));
    let e = solve_dare(&one, &one, &one, &m(1, 1, &[-1.0]), None, &opts).unwrap_err();
    assert!(
        matches!(e, DareError::RNotPositiveSemidefinite { .. }),
        "{e}"
    );
    // R = 0 with an input that no cost sees at any horizon.
    let e = solve_dare(&one, &one, &m(1, 1, &[0.0]), &m(1, 1, &[0.0]), None, &opts).unwrap_err();
    assert!(matches!(e, DareError::SingularInputWeight { .. }), "{e}");
    let e = solve_dare(&DMatrix::zeros(0, 0), &one, &one, &one, None, &opts).unwrap_err();
    assert!(matches!(e, DareError::Empty { matrix: "A" }));
}
