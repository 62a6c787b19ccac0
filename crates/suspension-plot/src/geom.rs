//! Clipping of polylines and polygons to the plot rectangle (pixel coordinates).

pub(crate) type Point = (f64, f64);

/// An axis-aligned rectangle, `x0 < x1`, `y0 < y1` (y grows downwards).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub(crate) fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    pub(crate) fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    pub(crate) fn contains(&self, p: Point) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
}

/// The part of segment `a`–`b` inside `r` (Liang–Barsky), if any.
pub(crate) fn clip_segment(r: &Rect, a: Point, b: Point) -> Option<(Point, Point)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                if t > t1 {
                    return None;
                }
                t0 = t0.max(t);
            } else {
                if t < t0 {
                    return None;
                }
                t1 = t1.min(t);
            }
        }
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// The visible pieces of a polyline (each with at least two points).
pub(crate) fn clip_polyline(r: &Rect, points: &[Point]) -> Vec<Vec<Point>> {
    let mut pieces = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    for w in points.windows(2) {
        match clip_segment(r, w[0], w[1]) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() >= 2 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(p);
                }
                current.push(q);
            }
            None => {
                if current.len() >= 2 {
                    pieces.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        pieces.push(current);
    }
    pieces
}

/// `polygon` clipped to `r` (Sutherland–Hodgman; `r` is convex, the polygon need not be).
pub(crate) fn clip_polygon(r: &Rect, polygon: &[Point]) -> Vec<Point> {
    let mut out = polygon.to_vec();
    for edge in 0..4 {
        let input = std::mem::take(&mut out);
        let Some(&last) = input.last() else {
            break;
        };
        let inside = |p: Point| match edge {
            0 => p.0 >= r.x0,
            1 => p.0 <= r.x1,
            2 => p.1 >= r.y0,
            _ => p.1 <= r.y1,
        };
        let cross = |a: Point, b: Point| match edge {
            0 | 1 => {
                let x = if edge == 0 { r.x0 } else { r.x1 };
                (x, a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1))
            }
            _ => {
                let y = if edge == 2 { r.y0 } else { r.y1 };
                (a.0 + (y - a.1) / (b.1 - a.1) * (b.0 - a.0), y)
            }
        };
        let mut prev = last;
        for &cur in &input {
            match (inside(prev), inside(cur)) {
                (true, true) => out.push(cur),
                (false, true) => {
                    out.push(cross(prev, cur));
                    out.push(cur);
                }
                (true, false) => out.push(cross(prev, cur)),
                (false, false) => {}
            }
            prev = cur;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: Rect = Rect {
        x0: 0.0,
        y0: 0.0,
        x1: 10.0,
        y1: 10.0,
    };

    #[test]
    fn segment_crossing_the_edge_is_cut() {
        let (p, q) = clip_segment(&R, (5.0, 5.0), (15.0, 5.0)).unwrap();
        assert_eq!(p, (5.0, 5.0));
        assert_eq!(q, (10.0, 5.0));
        assert!(clip_segment(&R, (11.0, 5.0), (15.0, 5.0)).is_none());
    }

    #[test]
    fn polyline_leaving_and_reentering_splits() {
        let pieces = clip_polyline(&R, &[(1.0, 1.0), (5.0, 20.0), (9.0, 1.0)]);
        assert_eq!(pieces.len(), 2);
        for piece in pieces {
            assert!(piece.iter().all(|&p| R.contains(p)));
        }
    }

    #[test]
    fn polygon_is_confined() {
        let clipped = clip_polygon(&R, &[(-5.0, 5.0), (5.0, -5.0), (15.0, 5.0), (5.0, 15.0)]);
        assert!(clipped.len() >= 4);
        assert!(clipped.iter().all(|&p| R.contains(p)));
    }
}
