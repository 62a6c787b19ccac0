//! Placement of marker labels so that no drawn line crosses them.
//!
//! A label is a box of the text's estimated size (the conservative width table of
//! `text.rs`, so the real glyphs fit inside it). The candidates are eight positions
//! around the marker (beside its corners, then beside its sides: NE, NW, SE, SW, E, W,
//! N, S), first at the usual 8 px and then on wider rings, and then every position of a
//! 5 px grid within [`SEARCH`] px of the marker, nearest first (curves fanning out of an
//! invariant point can cover every ring); the first candidate that lies inside the plot
//! area, is crossed by no line segment of the panel (series, band edges, reference
//! lines) and overlaps no other label or marker is taken. A box is crossed by a segment
//! exactly when the segment's part inside the box is not empty (the Liang–Barsky clip of
//! `geom.rs`). When no candidate is free, the first-ring one crossed by the fewest
//! segments (the usual NE one on ties) is taken. The work is bounded: at most
//! (2 · SEARCH / 5 + 1)² grid positions, each tested against the segments near the
//! marker.

use crate::geom::{clip_segment, Point, Rect};

/// Gaps (px) between the marker's centre and the nearest edge of the label box, ring by
/// ring: the first ring is where a label goes when nothing is in the way.
pub(crate) const RINGS: [f64; 3] = [8.0, 20.0, 40.0];

/// How far (px) from the marker the grid search looks for a free place.
pub(crate) const SEARCH: f64 = 250.0;
/// Spacing (px) of the grid search's positions.
const GRID_STEP: f64 = 5.0;

/// Whether segment `a`–`b` has a point inside or on `r`.
pub(crate) fn crosses(r: &Rect, a: Point, b: Point) -> bool {
    clip_segment(r, a, b).is_some()
}

/// Whether two boxes overlap (touching edges do not).
pub(crate) fn overlap(a: &Rect, b: &Rect) -> bool {
    a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
}

/// The eight candidate boxes of a `w` × `h` label around `(cx, cy)` at gap `d`.
pub(crate) fn candidates((cx, cy): Point, w: f64, h: f64, d: f64) -> [Rect; 8] {
    let b = |x0: f64, y0: f64| Rect {
        x0,
        y0,
        x1: x0 + w,
        y1: y0 + h,
    };
    // The diagonal ones keep the usual offset (d to the right or left, d above or
    // below); the side ones are centred on the marker.
    [
        b(cx + d, cy - d - h),       // NE
        b(cx - d - w, cy - d - h),   // NW
        b(cx + d, cy + d),           // SE
        b(cx - d - w, cy + d),       // SW
        b(cx + d, cy - h / 2.0),     // E
        b(cx - d - w, cy - h / 2.0), // W
        b(cx - w / 2.0, cy - d - h), // N
        b(cx - w / 2.0, cy + d),     // S
    ]
}

fn inside(area: &Rect, r: &Rect) -> bool {
    r.x0 >= area.x0 && r.x1 <= area.x1 && r.y0 >= area.y0 && r.y1 <= area.y1
}

/// The box chosen for a `w` × `h` label of the marker at `at` (see the module docs), and
/// the ring it came from (0: beside the marker; a later ring gets a leader line).
/// `segments` are the panel's drawn lines in px, `taken` the boxes of labels and
/// markers already placed.
pub(crate) fn place(
    at: Point,
    w: f64,
    h: f64,
    area: &Rect,
    segments: &[(Point, Point)],
    taken: &[Rect],
) -> (Rect, usize) {
    // Only segments that can reach a candidate matter.
    let reach = SEARCH + w + h;
    let near = Rect {
        x0: at.0 - reach,
        y0: at.1 - reach,
        x1: at.0 + reach,
        y1: at.1 + reach,
    };
    let nearby: Vec<(Point, Point)> = segments
        .iter()
        .copied()
        .filter(|&(a, b)| crosses(&near, a, b))
        .collect();
    let hits = |r: &Rect| nearby.iter().filter(|&&(a, b)| crosses(r, a, b)).count();
    let usable = |r: &Rect| inside(area, r) && !taken.iter().any(|t| overlap(t, r));
    let mut fallback: Option<(usize, Rect)> = None;
    for (ring, &d) in RINGS.iter().enumerate() {
        for r in candidates(at, w, h, d) {
            if !usable(&r) {
                continue;
            }
            let n = hits(&r);
            if n == 0 {
                return (r, ring);
            }
            if ring == 0 && fallback.is_none_or(|(m, _)| n < m) {
                fallback = Some((n, r));
            }
        }
    }
    // The grid search, nearest first: (squared distance to the marker, box).
    let steps = (2.0 * SEARCH / GRID_STEP) as i32;
    let mut grid: Vec<(f64, Rect)> = Vec::new();
    for i in 0..=steps {
        for j in 0..=steps {
            let x0 = at.0 - SEARCH + f64::from(i) * GRID_STEP - w / 2.0;
            let y0 = at.1 - SEARCH + f64::from(j) * GRID_STEP - h / 2.0;
            let r = Rect {
                x0,
                y0,
                x1: x0 + w,
                y1: y0 + h,
            };
            let (nx, ny) = nearest_point(&r, at);
            let d2 = (nx - at.0).powi(2) + (ny - at.1).powi(2);
            if d2 >= RINGS[0] * RINGS[0] && usable(&r) {
                grid.push((d2, r));
            }
        }
    }
    grid.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((_, r)) = grid.into_iter().find(|(_, r)| hits(r) == 0) {
        return (r, RINGS.len());
    }
    match fallback {
        Some((_, r)) => (r, 0),
        // Nothing fits inside the area: the usual place, clipped by the viewer.
        None => (candidates(at, w, h, RINGS[0])[0], 0),
    }
}

/// The point of `r` nearest to `p` (the end of a leader line).
pub(crate) fn nearest_point(r: &Rect, p: Point) -> Point {
    (p.0.clamp(r.x0, r.x1), p.1.clamp(r.y0, r.y1))
}

#[cfg(test)]
mod tests {
    use super::*;

    const AREA: Rect = Rect {
        x0: 0.0,
        y0: 0.0,
        x1: 400.0,
        y1: 300.0,
    };

    fn unit() -> Rect {
        Rect {
            x0: 10.0,
            y0: 10.0,
            x1: 20.0,
            y1: 20.0,
        }
    }

    #[test]
    fn box_segment_crossings() {
        let r = unit();
        // through, inside, touching a corner, along an edge
        assert!(crosses(&r, (0.0, 15.0), (30.0, 15.0)));
        assert!(crosses(&r, (12.0, 12.0), (13.0, 13.0)));
        assert!(crosses(&r, (0.0, 0.0), (10.0, 10.0)));
        assert!(crosses(&r, (10.0, 0.0), (10.0, 30.0)));
        // beside, passing a corner diagonally outside, ending short
        assert!(!crosses(&r, (0.0, 25.0), (30.0, 25.0)));
        assert!(!crosses(&r, (0.0, 19.0), (9.0, 28.0)));
        assert!(!crosses(&r, (0.0, 15.0), (9.9, 15.0)));
        // a degenerate segment is a point
        assert!(crosses(&r, (15.0, 15.0), (15.0, 15.0)));
        assert!(!crosses(&r, (25.0, 15.0), (25.0, 15.0)));
    }

    #[test]
    fn overlapping_boxes() {
        let a = unit();
        let moved = |dx: f64, dy: f64| Rect {
            x0: a.x0 + dx,
            y0: a.y0 + dy,
            x1: a.x1 + dx,
            y1: a.y1 + dy,
        };
        assert!(overlap(&a, &moved(5.0, 5.0)));
        assert!(!overlap(&a, &moved(10.0, 0.0)), "touching edges");
        assert!(!overlap(&a, &moved(0.0, 11.0)));
    }

    #[test]
    fn candidates_surround_the_marker_at_the_gap() {
        let (w, h) = (50.0, 12.0);
        let at = (200.0, 150.0);
        let c = candidates(at, w, h, 8.0);
        let centre = |r: &Rect| ((r.x0 + r.x1) / 2.0, (r.y0 + r.y1) / 2.0);
        // NE is up and to the right, SW down and to the left; E and W at the height of
        // the marker, N and S centred over it.
        assert!(centre(&c[0]).0 > at.0 && centre(&c[0]).1 < at.1);
        assert!(centre(&c[3]).0 < at.0 && centre(&c[3]).1 > at.1);
        assert_eq!(centre(&c[4]).1, at.1);
        assert_eq!(centre(&c[5]).1, at.1);
        assert_eq!(centre(&c[6]).0, at.0);
        assert_eq!(centre(&c[7]).0, at.0);
        for r in &c {
            assert!((r.width() - w).abs() < 1e-12 && (r.height() - h).abs() < 1e-12);
            // the marker itself (4.5 px circle) is never covered
            assert!(!crosses(r, (at.0 - 4.5, at.1), (at.0 + 4.5, at.1)));
            assert!(!crosses(r, (at.0, at.1 - 4.5), (at.0, at.1 + 4.5)));
        }
    }

    #[test]
    fn a_free_place_is_kept_and_a_crossed_one_avoided() {
        let (w, h) = (60.0, 12.0);
        let at = (200.0, 150.0);
        // Nothing in the way: the usual NE place.
        let (r, ring) = place(at, w, h, &AREA, &[], &[]);
        assert_eq!(ring, 0);
        assert_eq!((r.x0, r.y1), (208.0, 142.0));
        // A curve rising through the marker to the upper right crosses NE (and SW):
        // the label goes elsewhere, and no segment crosses it.
        let rising = [
            ((100.0, 250.0), (200.0, 150.0)),
            ((200.0, 150.0), (300.0, 50.0)),
        ];
        let (r, _) = place(at, w, h, &AREA, &rising, &[]);
        assert!(rising.iter().all(|&(a, b)| !crosses(&r, a, b)), "{r:?}");
        assert!(r.x1 < at.0, "NW is the next free candidate: {r:?}");
        // A fan of lines through the marker in every direction leaves no place on the
        // first ring; a wider ring has one.
        let fan: Vec<(Point, Point)> = (0..16)
            .map(|k| {
                let t = std::f64::consts::PI * k as f64 / 16.0;
                let (dx, dy) = (30.0 * t.cos(), 30.0 * t.sin());
                ((at.0 - dx, at.1 - dy), (at.0 + dx, at.1 + dy))
            })
            .collect();
        let (r, ring) = place(at, w, h, &AREA, &fan, &[]);
        assert!(ring > 0);
        assert!(fan.iter().all(|&(a, b)| !crosses(&r, a, b)), "{r:?}");
        // An earlier label is not covered.
        let first = place(at, w, h, &AREA, &[], &[]).0;
        let (second, _) = place(at, w, h, &AREA, &[], &[first]);
        assert!(!overlap(&first, &second));
        // Near the right edge of the area the label stays inside.
        let (r, _) = place((395.0, 150.0), w, h, &AREA, &[], &[]);
        assert!(r.x1 <= AREA.x1 && r.x0 >= AREA.x0);
        // Everything crossed: the least crossed first-ring candidate, inside the area.
        let grid: Vec<(Point, Point)> = (0..80)
            .map(|k| ((0.0, 3.75 * k as f64 + 0.5), (400.0, 3.75 * k as f64 + 0.5)))
            .collect();
        let (r, ring) = place(at, w, h, &AREA, &grid, &[]);
        assert_eq!(ring, 0);
        assert!(r.x0 >= 0.0 && r.x1 <= 400.0);
    }

    #[test]
    fn leader_lines_end_on_the_box() {
        let r = unit();
        assert_eq!(nearest_point(&r, (0.0, 0.0)), (10.0, 10.0));
        assert_eq!(nearest_point(&r, (15.0, 40.0)), (15.0, 20.0));
        assert_eq!(nearest_point(&r, (12.0, 12.0)), (12.0, 12.0));
    }
}
