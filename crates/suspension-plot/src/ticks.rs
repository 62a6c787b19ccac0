//! Axis mapping, automatic ranges and "nice" ticks.

use crate::text::{scaled_decimal, scaled_scientific, Label};
use crate::Scale;

/// Largest magnitude a data value may have (beyond it, spans could overflow).
pub(crate) const MAX_MAGNITUDE: f64 = 1e300;
/// Smallest positive value on a log axis.
pub(crate) const MIN_LOG: f64 = 1e-300;

/// Whether `v` can be placed on an axis with `scale`.
pub(crate) fn valid(scale: Scale, v: f64) -> bool {
    v.is_finite()
        && v.abs() <= MAX_MAGNITUDE
        && match scale {
            Scale::Linear => true,
            Scale::Log10 => v >= MIN_LOG,
        }
}

fn transform(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log10 => v.log10(),
    }
}

/// Maps data values of one axis to the unit interval (0 at `min`, 1 at `max`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisMap {
    pub scale: Scale,
    pub min: f64,
    pub max: f64,
    /// Linear tick step to use when its labels fit (from [`auto_range`]).
    pub preferred_step: Option<Step>,
    t0: f64,
    t1: f64,
}

impl AxisMap {
    /// `min < max`, both valid for `scale` (checked by the caller).
    pub(crate) fn new(scale: Scale, min: f64, max: f64) -> Self {
        Self {
            scale,
            min,
            max,
            preferred_step: None,
            t0: transform(scale, min),
            t1: transform(scale, max),
        }
    }

    /// Position of `v` on the unit interval; `None` for a value the axis cannot show.
    /// Values outside the range give positions outside `[0, 1]` (for clipping).
    pub(crate) fn unit(&self, v: f64) -> Option<f64> {
        if !valid(self.scale, v) {
            return None;
        }
        let u = (transform(self.scale, v) - self.t0) / (self.t1 - self.t0);
        (u.is_finite() && u.abs() <= MAX_MAGNITUDE).then_some(u)
    }

    /// Whether `v` lies within the range (with a tolerance of 1e-9 of its length).
    pub(crate) fn contains(&self, v: f64) -> bool {
        self.unit(v)
            .is_some_and(|u| (-1e-9..=1.0 + 1e-9).contains(&u))
    }
}

/// A tick: a grid line, a tick mark, and possibly a label.
#[derive(Clone, Debug)]
pub(crate) struct Tick {
    pub value: f64,
    pub label: Option<Label>,
    /// Decades on a log axis and every tick on a linear one: darker grid line.
    pub major: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Orientation {
    Horizontal,
    Vertical,
}

/// A step `m · 10^e` with `m` in {1, 2, 5}.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Step {
    m: i64,
    e: i32,
}

impl Step {
    /// The smallest 1–2–5 step not below `raw` (> 0, finite).
    fn covering(raw: f64) -> Self {
        let mut e = raw.log10().floor() as i32;
        let mut f = raw / 10f64.powi(e);
        if f >= 10.0 {
            e += 1;
            f /= 10.0;
        } else if f < 1.0 {
            e -= 1;
            f *= 10.0;
        }
        const TOL: f64 = 1e-9;
        if f <= 1.0 + TOL {
            Self { m: 1, e }
        } else if f <= 2.0 + TOL {
            Self { m: 2, e }
        } else if f <= 5.0 + TOL {
            Self { m: 5, e }
        } else {
            Self { m: 1, e: e + 1 }
        }
    }

    fn next(self) -> Self {
        match self.m {
            1 => Self { m: 2, e: self.e },
            2 => Self { m: 5, e: self.e },
            _ => Self {
                m: 1,
                e: self.e + 1,
            },
        }
    }

    fn previous(self) -> Self {
        match self.m {
            5 => Self { m: 2, e: self.e },
            2 => Self { m: 1, e: self.e },
            _ => Self {
                m: 5,
                e: self.e - 1,
            },
        }
    }

    fn value(self) -> f64 {
        scaled_value(self.m, self.e)
    }
}

/// `n · 10^e` rounded once (dividing for negative `e`, so that 3 · 10⁻¹ is 0.3).
fn scaled_value(n: i64, e: i32) -> f64 {
    if e >= 0 {
        n as f64 * 10f64.powi(e)
    } else {
        n as f64 / 10f64.powi(-e)
    }
}

/// An automatic range, with the linear tick step it was widened to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AutoRange {
    pub min: f64,
    pub max: f64,
    pub step: Option<Step>,
}

/// Closest spacing of linear ticks that an automatic range may ask for.
fn min_spacing(orientation: Orientation) -> f64 {
    match orientation {
        Orientation::Horizontal => 55.0,
        Orientation::Vertical => 28.0,
    }
}

fn target_spacing(orientation: Orientation) -> f64 {
    match orientation {
        Orientation::Horizontal => 80.0,
        Orientation::Vertical => 45.0,
    }
}

/// An automatic range enclosing `lo..=hi` (valid values, `lo ≤ hi`), extended outwards
/// to tick-friendly values. `len_px` is the (approximate) axis length.
pub(crate) fn auto_range(
    scale: Scale,
    lo: f64,
    hi: f64,
    len_px: f64,
    orientation: Orientation,
) -> AutoRange {
    match scale {
        Scale::Linear => {
            let (mut lo, mut hi) = (lo, hi);
            let magnitude = lo.abs().max(hi.abs());
            if hi - lo <= 1e-9 * magnitude || hi - lo < 1e-200 {
                let c = 0.5 * (lo + hi);
                let d = if c.abs() > 1e-200 { 0.1 * c.abs() } else { 1.0 };
                lo = c - d;
                hi = c + d;
            }
            // Widen to multiples of a 1–2–5 step. The step for the target spacing
            // is kept when it wastes at most 10 % of the axis; otherwise a finer step
            // (ticks still `min_spacing` apart) that wastes less is taken.
            let target = len_px / target_spacing(orientation);
            let s0 = Step::covering((hi - lo) / target.max(2.0));
            let widen = |step: Step| {
                let s = step.value();
                ((lo / s).floor() * s, (hi / s).ceil() * s)
            };
            let waste = |(a, b): (f64, f64)| (b - a) / (hi - lo) - 1.0;
            let mut best = (s0, widen(s0));
            if waste(best.1) > 0.1 {
                let score = |step: Step, r: (f64, f64)| {
                    let spacing = len_px * step.value() / (r.1 - r.0);
                    (
                        (waste(r) * 100.0).round(),
                        (spacing / target_spacing(orientation)).ln().abs(),
                    )
                };
                let mut best_score = score(best.0, best.1);
                for step in [s0.previous(), s0.previous().previous()] {
                    let r = widen(step);
                    let spacing = len_px * step.value() / (r.1 - r.0);
                    if spacing < min_spacing(orientation) {
                        continue;
                    }
                    let sc = score(step, r);
                    if sc < best_score {
                        best = (step, r);
                        best_score = sc;
                    }
                }
            }
            let (step, (a, b)) = best;
            if a.is_finite()
                && b.is_finite()
                && a < b
                && a.abs() <= MAX_MAGNITUDE
                && b.abs() <= MAX_MAGNITUDE
            {
                AutoRange {
                    min: a,
                    max: b,
                    step: Some(step),
                }
            } else {
                AutoRange {
                    min: lo,
                    max: hi,
                    step: None,
                }
            }
        }
        Scale::Log10 => {
            let (mut lo, mut hi) = (lo, hi);
            if hi / lo < 1.0 + 1e-9 {
                let r = 10f64.sqrt();
                lo = (lo / r).max(MIN_LOG);
                hi = (hi * r).min(MAX_MAGNITUDE);
            }
            let decades = (hi / lo).log10();
            let (a, b) = if decades > 3.0 {
                (
                    10f64.powi(lo.log10().floor() as i32),
                    10f64.powi(hi.log10().ceil() as i32),
                )
            } else {
                (floor_125(lo), ceil_125(hi))
            };
            let (min, max) = if valid(Scale::Log10, a) && valid(Scale::Log10, b) && a < b {
                (a, b)
            } else {
                (lo, hi)
            };
            AutoRange {
                min,
                max,
                step: None,
            }
        }
    }
}

/// Largest value {1, 2, 5} × 10ⁿ not above `v` (> 0), keeping `v` itself when it is one.
fn floor_125(v: f64) -> f64 {
    let e = v.log10().floor() as i32;
    let f = v / 10f64.powi(e);
    const TOL: f64 = 1e-9;
    let m = if f >= 10.0 * (1.0 - TOL) {
        10
    } else if f >= 5.0 * (1.0 - TOL) {
        5
    } else if f >= 2.0 * (1.0 - TOL) {
        2
    } else if f >= 1.0 - TOL {
        1
    } else {
        return 5.0 * 10f64.powi(e - 1);
    };
    scaled_value(m, e)
}

/// Smallest value {1, 2, 5} × 10ⁿ not below `v` (> 0).
fn ceil_125(v: f64) -> f64 {
    let e = v.log10().floor() as i32;
    let f = v / 10f64.powi(e);
    const TOL: f64 = 1e-9;
    let m = if f <= 1.0 + TOL {
        1
    } else if f <= 2.0 + TOL {
        2
    } else if f <= 5.0 + TOL {
        5
    } else {
        10
    };
    scaled_value(m, e)
}

/// The ticks of an axis of `len_px` pixels whose labels use `font_size` px.
/// `width_of` estimates a label's width in px.
pub(crate) fn ticks(
    map: &AxisMap,
    len_px: f64,
    orientation: Orientation,
    font_size: f64,
) -> Vec<Tick> {
    match map.scale {
        Scale::Linear => linear_axis(map, len_px, orientation, font_size),
        Scale::Log10 => log_axis(map, len_px, orientation, font_size),
    }
}

/// Whether the labelled ticks (ascending) can be printed without overlapping.
fn labels_fit(
    ticks: &[Tick],
    map: &AxisMap,
    len_px: f64,
    orientation: Orientation,
    font_size: f64,
) -> bool {
    let mut previous: Option<(f64, f64)> = None;
    for tick in ticks {
        let (Some(label), Some(u)) = (&tick.label, map.unit(tick.value)) else {
            continue;
        };
        let pos = u * len_px;
        let (half, gap) = match orientation {
            Orientation::Horizontal => (0.5 * label.width(font_size), 10.0),
            Orientation::Vertical => (0.55 * font_size, 4.0),
        };
        if let Some((p, h)) = previous {
            if (pos - p).abs() < h + half + gap {
                return false;
            }
        }
        previous = Some((pos, half));
    }
    true
}

/// Ticks at the multiples of `step` within the range; `None` when they cannot be
/// counted exactly (more than 1000, or offsets beyond 1e15 steps).
fn linear_ticks(min: f64, max: f64, step: Step) -> Option<Vec<Tick>> {
    let s = step.value();
    let k0 = (min / s - 1e-9).ceil();
    let k1 = (max / s + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k0.abs() > 1e15 || k1.abs() > 1e15 || k1 - k0 > 1000.0
    {
        return None;
    }
    let (k0, k1) = (k0 as i64, k1 as i64);
    let largest = k0.unsigned_abs().max(k1.unsigned_abs()) as f64 * s;
    let scientific = largest >= 1e6 || step.e <= -5;
    Some(
        (k0..=k1)
            .map(|k| {
                let n = k * step.m;
                Tick {
                    value: scaled_value(n, step.e),
                    label: Some(if scientific {
                        scaled_scientific(n, step.e)
                    } else {
                        Label::plain(scaled_decimal(n, step.e))
                    }),
                    major: true,
                }
            })
            .collect(),
    )
}

/// 1–2–5 ticks, as dense as the labels allow.
fn linear_axis(map: &AxisMap, len_px: f64, orientation: Orientation, font_size: f64) -> Vec<Tick> {
    if let Some(step) = map.preferred_step {
        if let Some(ticks) = linear_ticks(map.min, map.max, step) {
            if ticks.len() >= 2 && labels_fit(&ticks, map, len_px, orientation, font_size) {
                return ticks;
            }
        }
    }
    let target = (len_px / target_spacing(orientation)).max(2.0);
    let span = map.max - map.min;
    let mut step = Step::covering(span / target);
    let mut last_usable: Option<Vec<Tick>> = None;
    for _ in 0..40 {
        match linear_ticks(map.min, map.max, step) {
            Some(ticks) if ticks.len() >= 2 => {
                if labels_fit(&ticks, map, len_px, orientation, font_size) {
                    return ticks;
                }
                last_usable = Some(ticks);
            }
            Some(_) => break,
            None => {}
        }
        step = step.next();
    }
    last_usable.unwrap_or_else(|| end_ticks(map))
}

/// Last resort: the two ends of the range, labelled with their shortest decimal form.
fn end_ticks(map: &AxisMap) -> Vec<Tick> {
    [map.min, map.max]
        .into_iter()
        .map(|v| Tick {
            value: v,
            label: Some(Label::plain(format!("{v}").replace('-', "\u{2212}"))),
            major: true,
        })
        .collect()
}

/// Decades, with minor ticks 2..9 where there is room; 2 and 5 (or every mantissa)
/// labelled too on short ranges; every k-th decade labelled on long ones.
fn log_axis(map: &AxisMap, len_px: f64, orientation: Orientation, font_size: f64) -> Vec<Tick> {
    let (l0, l1) = (map.min.log10(), map.max.log10());
    let k_lo = (l0 - 1e-9).floor() as i32;
    let k_hi = (l1 + 1e-9).floor() as i32;
    let px_per_decade = len_px / (l1 - l0);
    let lo = map.min * (1.0 - 1e-9);
    let hi = map.max * (1.0 + 1e-9);

    // (mantissa, exponent, value) of every candidate in range, ascending.
    let mut candidates: Vec<(i64, i32, f64)> = Vec::new();
    for k in k_lo..=k_hi {
        for m in 1..=9 {
            let v = scaled_value(m, k);
            if v >= lo && v <= hi {
                candidates.push((m, k, v));
            }
        }
    }

    let build = |labelled: &dyn Fn(i64, i32) -> bool| -> Vec<Tick> {
        let plain = candidates
            .iter()
            .filter(|&&(m, k, _)| labelled(m, k))
            .all(|&(_, k, _)| (-2..=4).contains(&k));
        candidates
            .iter()
            .filter(|&&(m, k, _)| {
                labelled(m, k) || (m == 1 && px_per_decade >= 4.0) || px_per_decade >= 25.0
            })
            .map(|&(m, k, v)| Tick {
                value: v,
                label: labelled(m, k).then(|| {
                    if plain {
                        Label::plain(scaled_decimal(m, k))
                    } else {
                        scaled_scientific(m, k)
                    }
                }),
                major: m == 1,
            })
            .collect()
    };
    let count = |ticks: &[Tick]| ticks.iter().filter(|t| t.label.is_some()).count();
    let fits = |ticks: &[Tick]| labels_fit(ticks, map, len_px, orientation, font_size);

    // From sparse to dense: decades, 1–2–5, every mantissa. Take the first with at
    // least four labels that fits, else the densest that fits.
    let sets: [&dyn Fn(i64, i32) -> bool; 3] = [
        &|m, _| m == 1,
        &|m, _| m == 1 || m == 2 || m == 5,
        &|_, _| true,
    ];
    let mut chosen: Option<Vec<Tick>> = None;
    for set in sets {
        let ticks = build(set);
        if !fits(&ticks) {
            break;
        }
        let n = count(&ticks);
        chosen = Some(ticks);
        if n >= 4 {
            break;
        }
    }
    match chosen {
        Some(ticks) if count(&ticks) >= 2 => ticks,
        Some(_) => linear_axis(map, len_px, orientation, font_size),
        None => {
            // Too many decades: label every k-th.
            for every in [2, 3, 5, 10, 20, 50, 100, 200] {
                let ticks = build(&|m, k| m == 1 && k.rem_euclid(every) == 0);
                if fits(&ticks) {
                    return ticks;
                }
            }
            build(&|m, k| m == 1 && k.rem_euclid(500) == 0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &[Tick]) -> Vec<String> {
        ticks
            .iter()
            .filter_map(|t| t.label.as_ref())
            .map(|l| match &l.sup {
                Some(s) => format!("{}^{}", l.text, s),
                None => l.text.clone(),
            })
            .collect()
    }

    #[test]
    fn steps_are_1_2_5() {
        assert_eq!(Step::covering(0.3), Step { m: 5, e: -1 });
        assert_eq!(Step::covering(1.0), Step { m: 1, e: 0 });
        assert_eq!(Step::covering(1.5), Step { m: 2, e: 0 });
        assert_eq!(Step::covering(7.0), Step { m: 1, e: 1 });
        assert_eq!(Step { m: 5, e: 0 }.next(), Step { m: 1, e: 1 });
    }

    #[test]
    fn linear_db_axis() {
        let map = AxisMap::new(Scale::Linear, -40.0, 10.0);
        let t = ticks(&map, 380.0, Orientation::Vertical, 12.0);
        assert_eq!(labels(&t), ["−40", "−30", "−20", "−10", "0", "10"]);
    }

    #[test]
    fn decimal_labels_keep_their_precision() {
        let map = AxisMap::new(Scale::Linear, 0.0, 1.4);
        let t = ticks(&map, 380.0, Orientation::Vertical, 12.0);
        assert_eq!(
            labels(&t),
            ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0", "1.2", "1.4"]
        );
    }

    #[test]
    fn log_1_to_15_hz() {
        let map = AxisMap::new(Scale::Log10, 1.0, 15.0);
        let t = ticks(&map, 560.0, Orientation::Horizontal, 12.0);
        assert_eq!(labels(&t), ["1", "2", "5", "10"]);
        // minor ticks 2..9 and 10 plus 11..15 are not ticks, but 3, 4, 6.. are
        assert_eq!(t.len(), 10);
    }

    #[test]
    fn log_bode_axis_has_decades_and_minor_ticks_2_to_9() {
        // 0.1–100 Hz over 560 px (187 px a decade): decades labelled, 1..9 ticks each.
        let map = AxisMap::new(Scale::Log10, 0.1, 100.0);
        let t = ticks(&map, 560.0, Orientation::Horizontal, 12.0);
        assert_eq!(labels(&t)[..], ["0.1", "1", "10", "100"]);
        let values: Vec<f64> = t.iter().map(|t| t.value).collect();
        let mut expected = Vec::new();
        for e in -1..=1 {
            for m in 1..=9 {
                expected.push(scaled_value(m, e));
            }
        }
        expected.push(100.0);
        assert_eq!(values, expected);
        assert!(t.iter().all(|t| t.major == (t.label.is_some())));
        // The mapping is log10(v / min) / 3 decades: 1 Hz a third of the way, 10 Hz two
        // thirds, and strictly increasing over the ticks.
        for (v, u) in [
            (0.1, 0.0),
            (1.0, 1.0 / 3.0),
            (10.0, 2.0 / 3.0),
            (100.0, 1.0),
        ] {
            assert!((map.unit(v).unwrap() - u).abs() < 1e-15, "{v}");
        }
        let units: Vec<f64> = values.iter().map(|&v| map.unit(v).unwrap()).collect();
        assert!(units.windows(2).all(|w| w[0] < w[1]), "{units:?}");
        // A value ≤ 0 has no position on a log axis.
        assert_eq!(map.unit(0.0), None);
        assert_eq!(map.unit(-1.0), None);
    }

    #[test]
    fn log_psd_axis_uses_powers_of_ten() {
        let map = AxisMap::new(Scale::Log10, 1e-8, 1e-2);
        let t = ticks(&map, 380.0, Orientation::Vertical, 12.0);
        assert_eq!(labels(&t)[0], "10^−8");
        assert_eq!(labels(&t).len(), 7);
    }

    #[test]
    fn many_decades_are_thinned() {
        let map = AxisMap::new(Scale::Log10, 1e-100, 1e100);
        let t = ticks(&map, 300.0, Orientation::Vertical, 12.0);
        let l = labels(&t);
        assert!(l.len() >= 2 && l.len() <= 20, "{l:?}");
    }

    #[test]
    fn narrow_log_range_falls_back_to_linear_ticks() {
        let map = AxisMap::new(Scale::Log10, 10.0, 10.5);
        let t = ticks(&map, 560.0, Orientation::Horizontal, 12.0);
        assert!(labels(&t).len() >= 3, "{:?}", labels(&t));
    }

    #[test]
    fn auto_ranges() {
        let h = Orientation::Horizontal;
        let v = Orientation::Vertical;
        let r = |scale, lo, hi, len, o| {
            let a = auto_range(scale, lo, hi, len, o);
            (a.min, a.max)
        };
        assert_eq!(r(Scale::Linear, -38.2, 2.1, 380.0, v), (-40.0, 5.0));
        assert_eq!(r(Scale::Linear, 0.0, 5.0, 560.0, h), (0.0, 5.0));
        // Step 5 would give 0..20; step 2 wastes less and is still 34 px apart.
        assert_eq!(r(Scale::Linear, 0.0, 15.3, 275.0, v), (0.0, 16.0));
        assert_eq!(r(Scale::Linear, -178.0, 72.0, 250.0, v), (-200.0, 100.0));
        assert_eq!(r(Scale::Log10, 1.0, 15.0, 560.0, h), (1.0, 20.0));
        assert_eq!(r(Scale::Log10, 0.011, 90.0, 560.0, h), (0.01, 100.0));
        assert_eq!(r(Scale::Log10, 3e-8, 2e-3, 380.0, v), (1e-8, 1e-2));
        let (a, b) = r(Scale::Linear, 3.0, 3.0, 380.0, v);
        assert!(a < 3.0 && b > 3.0);
        let (a, b) = r(Scale::Log10, 3.0, 3.0, 380.0, v);
        assert!(a < 3.0 && b > 3.0);
    }
}
