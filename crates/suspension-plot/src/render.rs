//! Layout and SVG output.

use std::fmt::Write as _;

use crate::error::PlotError;
use crate::geom::{clip_polygon, clip_polyline, Point, Rect};
use crate::labels;
use crate::text::{
    coord, escape, fnv1a, text_width, truncate_to_width, Label, FNV_OFFSET, FONT_FAMILY, SUP_SCALE,
};
use crate::ticks::{auto_range, ticks, valid, AxisMap, Orientation, Tick, MAX_MAGNITUDE, MIN_LOG};
use crate::{
    Axis, Band, Chart, Color, Figure, LegendPosition, LineStyle, Marker, Reference, Scale, Series,
    PALETTE, STYLE_CYCLE,
};

// Layout constants (px).
const PAD: f64 = 12.0;
const FS_TITLE: f64 = 16.0;
const FS_AXIS: f64 = 13.0;
const FS_TICK: f64 = 12.0;
const FS_LEGEND: f64 = 12.0;
const FS_PANEL: f64 = 13.0;
const FS_MARKER: f64 = 12.0;
const FS_NOTE: f64 = 12.0;
const TICK_MAJOR: f64 = 5.0;
const TICK_MINOR: f64 = 3.0;
const LINE_WIDTH: f64 = 1.8;
const PANEL_GAP: f64 = 14.0;
const LEGEND_ROW: f64 = 18.0;
const LEGEND_SWATCH: f64 = 28.0;
const LEGEND_INSET: f64 = 8.0;
const LEGEND_GAP: f64 = 14.0;
const LEGEND_COLUMN_GAP: f64 = 18.0;
const MIN_PLOT_WIDTH: f64 = 80.0;
const MIN_PLOT_HEIGHT: f64 = 40.0;
/// Height of the panel title line above a panel.
const PANEL_TITLE_H: f64 = FS_PANEL * 1.3 + 2.0;
/// Space under the bottom panel: tick marks, tick labels, axis label.
const X_AXIS_H: f64 = TICK_MAJOR + 3.0 + FS_TICK * 0.78 + 3.0 + 7.0 + FS_AXIS * 0.9 + 4.0;

const GRID_MAJOR: &str = "#c8c8c8";
const GRID_MINOR: &str = "#e6e6e6";
const REFERENCE_GREY: &str = "#555555";
const SPAN_OPACITY: &str = "0.07";
const BAND_OPACITY: &str = "0.22";

/// Renders a single-panel chart as a standalone SVG document.
///
/// # Errors
/// [`PlotError`] when there is nothing to draw, no drawable point, an invalid explicit
/// range, or a size outside 200 × 150 ..= 20000 × 20000 px (or too small for the labels).
pub fn render_svg(chart: &Chart) -> Result<String, PlotError> {
    let figure = FigureIn {
        title: &chart.title,
        note: "",
        x: &chart.x,
        panels: vec![PanelIn {
            title: "",
            y: &chart.y,
            series: &chart.series,
            markers: &chart.markers,
            bands: &chart.bands,
            references: &chart.references,
            what: format!("chart {:?}", chart.title),
            of: String::new(),
        }],
        width: chart.width_px,
        height: chart.height_px,
        legend: chart.legend,
    };
    render(&figure)
}

/// Renders panels stacked over a shared x axis as a standalone SVG document.
///
/// # Errors
/// As [`render_svg`], for any panel; and [`PlotError::NoPanels`] without panels.
pub fn render_figure_svg(figure: &Figure) -> Result<String, PlotError> {
    if figure.panels.is_empty() {
        return Err(PlotError::NoPanels {
            title: figure.title.clone(),
        });
    }
    let several = figure.panels.len() > 1;
    let panels = figure
        .panels
        .iter()
        .enumerate()
        .map(|(i, p)| PanelIn {
            title: &p.title,
            y: &p.y,
            series: &p.series,
            markers: &p.markers,
            bands: &p.bands,
            references: &p.references,
            what: format!(
                "panel {} ({:?}) of figure {:?}",
                i + 1,
                p.title,
                figure.title
            ),
            of: if several {
                format!(" of panel {} ({:?})", i + 1, p.title)
            } else {
                String::new()
            },
        })
        .collect();
    render(&FigureIn {
        title: &figure.title,
        note: &figure.note,
        x: &figure.x,
        panels,
        width: figure.width_px,
        height: figure.height_px,
        legend: figure.legend,
    })
}

struct PanelIn<'a> {
    title: &'a str,
    y: &'a Axis,
    series: &'a [Series],
    markers: &'a [Marker],
    bands: &'a [Band],
    references: &'a [Reference],
    /// For error messages: `chart "T"` or `panel 2 ("phase") of figure "T"`.
    what: String,
    /// For axis errors: empty or ` of panel 2 ("phase")`.
    of: String,
}

impl PanelIn<'_> {
    /// Every data point that takes part in drawing and automatic ranges.
    fn data(&self) -> impl Iterator<Item = Point> + '_ {
        self.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(
                self.bands
                    .iter()
                    .flat_map(|b| b.lower.iter().chain(b.upper.iter()).copied()),
            )
            .chain(self.markers.iter().map(|m| (m.x, m.y)))
    }
}

struct FigureIn<'a> {
    title: &'a str,
    note: &'a str,
    x: &'a Axis,
    panels: Vec<PanelIn<'a>>,
    width: u32,
    height: u32,
    legend: LegendPosition,
}

fn scale_name(scale: Scale) -> &'static str {
    match scale {
        Scale::Linear => "linear",
        Scale::Log10 => "log10",
    }
}

fn check_range(axis: &Axis, name: &'static str, of: &str) -> Result<(), PlotError> {
    let Some((min, max)) = axis.range else {
        return Ok(());
    };
    let fail = |reason: String| PlotError::InvalidRange {
        axis: name,
        label: axis.label.clone(),
        of: of.to_string(),
        min,
        max,
        reason,
    };
    for (what, v) in [("minimum", min), ("maximum", max)] {
        if !v.is_finite() {
            return Err(fail(format!("{what} {v} is not finite")));
        }
        if v.abs() > MAX_MAGNITUDE {
            return Err(fail(format!("{what} {v} is beyond ±1e300")));
        }
    }
    if !(min < max) {
        return Err(fail(format!(
            "minimum {min} must be less than maximum {max}"
        )));
    }
    match axis.scale {
        Scale::Linear => {
            if max - min <= 1e-12 * min.abs().max(max.abs()) || max - min < 1e-200 {
                return Err(fail(format!(
                    "span {} is too narrow to label (needs more than 1e-12 of the magnitude)",
                    max - min
                )));
            }
        }
        Scale::Log10 => {
            if !(min > 0.0) {
                return Err(fail(format!("minimum {min} must be > 0 on a log axis")));
            }
            if min < MIN_LOG {
                return Err(fail(format!("minimum {min} is below 1e-300")));
            }
            if max / min < 1.0 + 1e-9 {
                return Err(fail(format!(
                    "ratio max/min = {} is too close to 1",
                    max / min
                )));
            }
        }
    }
    Ok(())
}

/// What a legend entry shows.
#[derive(Clone, Debug, PartialEq)]
enum Swatch {
    Line(Color, LineStyle),
    Fill(Color),
    ReferenceLine,
    ReferenceSpan,
}

#[derive(Clone, Debug, PartialEq)]
struct Entry {
    label: String,
    swatch: Swatch,
}

fn series_style(s: &Series, index: usize) -> (Color, LineStyle) {
    (
        s.color.unwrap_or(PALETTE[index % PALETTE.len()]),
        s.style.unwrap_or(STYLE_CYCLE[index % STYLE_CYCLE.len()]),
    )
}

fn band_color(b: &Band, index: usize) -> Color {
    b.color.unwrap_or(if index == 0 {
        Color::GREY
    } else {
        PALETTE[(index - 1) % PALETTE.len()]
    })
}

fn legend_entries(panels: &[PanelIn<'_>]) -> Vec<Entry> {
    let mut entries: Vec<Entry> = Vec::new();
    let mut push = |label: &str, swatch: Swatch| {
        if label.is_empty() {
            return;
        }
        let e = Entry {
            label: label.to_string(),
            swatch,
        };
        if !entries.contains(&e) {
            entries.push(e);
        }
    };
    for p in panels {
        for (i, s) in p.series.iter().enumerate() {
            let (c, st) = series_style(s, i);
            push(&s.label, Swatch::Line(c, st));
        }
        for (i, b) in p.bands.iter().enumerate() {
            push(&b.label, Swatch::Fill(band_color(b, i)));
        }
        for r in p.references {
            match r {
                Reference::XLine { label, .. } | Reference::YLine { label, .. } => {
                    push(label, Swatch::ReferenceLine);
                }
                Reference::XSpan { label, .. } | Reference::YSpan { label, .. } => {
                    push(label, Swatch::ReferenceSpan);
                }
            }
        }
    }
    entries
}

fn entry_width(e: &Entry) -> f64 {
    LEGEND_SWATCH + 6.0 + text_width(&e.label, FS_LEGEND)
}

/// The legend as laid out: where, how many columns, and the (possibly truncated) labels.
struct LegendLayout {
    position: LegendPosition,
    entries: Vec<Entry>,
    columns: usize,
    column_width: f64,
    /// Outer size of the legend box.
    width: f64,
    height: f64,
}

fn legend_below(entries: &[Entry], width: f64) -> LegendLayout {
    let avail = width - 2.0 * PAD - 2.0 * LEGEND_INSET;
    let widest = entries.iter().map(entry_width).fold(0.0, f64::max);
    let column_width = (widest + LEGEND_COLUMN_GAP).min(avail + LEGEND_COLUMN_GAP);
    let columns =
        (((avail + LEGEND_COLUMN_GAP) / column_width).floor() as usize).clamp(1, entries.len());
    let rows = entries.len().div_ceil(columns);
    // Only a label wider than the whole legend is truncated: when the columns are as wide
    // as the widest entry, every label fits by construction (recomputing its width from
    // the column's would lose it to rounding and truncate the widest label).
    let fits = widest <= avail;
    let max_label = column_width - LEGEND_COLUMN_GAP - LEGEND_SWATCH - 6.0;
    let entries = entries
        .iter()
        .map(|e| Entry {
            label: if fits {
                e.label.clone()
            } else {
                truncate_to_width(&e.label, FS_LEGEND, max_label)
            },
            swatch: e.swatch.clone(),
        })
        .collect();
    LegendLayout {
        position: LegendPosition::Below,
        entries,
        columns,
        column_width,
        width: columns as f64 * column_width - LEGEND_COLUMN_GAP + 2.0 * LEGEND_INSET,
        height: rows as f64 * LEGEND_ROW + 8.0,
    }
}

fn legend_right(entries: &[Entry]) -> LegendLayout {
    let widest = entries.iter().map(entry_width).fold(0.0, f64::max);
    LegendLayout {
        position: LegendPosition::Right,
        entries: entries.to_vec(),
        columns: 1,
        column_width: widest,
        width: widest + 2.0 * LEGEND_INSET,
        height: entries.len() as f64 * LEGEND_ROW + 8.0,
    }
}

/// Vertical layout of the panels' plot areas: (top, height) each.
fn panel_rows(fig: &FigureIn<'_>, top: f64, bottom_reserved: f64) -> Vec<(f64, f64)> {
    let n = fig.panels.len();
    let titles: f64 = fig
        .panels
        .iter()
        .map(|p| {
            if p.title.is_empty() {
                0.0
            } else {
                PANEL_TITLE_H
            }
        })
        .sum();
    let total =
        f64::from(fig.height) - top - bottom_reserved - titles - PANEL_GAP * (n as f64 - 1.0);
    let h = total / n as f64;
    let mut y = top;
    let mut rows = Vec::with_capacity(n);
    for (i, p) in fig.panels.iter().enumerate() {
        if i > 0 {
            y += PANEL_GAP;
        }
        if !p.title.is_empty() {
            y += PANEL_TITLE_H;
        }
        rows.push((y, h));
        y += h;
    }
    rows
}

fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

fn reference_values(references: &[Reference], x_axis: bool) -> Vec<f64> {
    let mut out = Vec::new();
    for r in references {
        match (r, x_axis) {
            (Reference::XLine { x, .. }, true) => out.push(*x),
            (Reference::YLine { y, .. }, false) => out.push(*y),
            (Reference::XSpan { from, to, .. }, true)
            | (Reference::YSpan { from, to, .. }, false) => {
                out.extend([*from, *to]);
            }
            _ => {}
        }
    }
    out
}

fn render(fig: &FigureIn<'_>) -> Result<String, PlotError> {
    if !(200..=20000).contains(&fig.width) || !(150..=20000).contains(&fig.height) {
        return Err(PlotError::InvalidSize {
            width: fig.width,
            height: fig.height,
            reason: "the width must be 200..=20000 px and the height 150..=20000 px".into(),
        });
    }
    let (w, h) = (f64::from(fig.width), f64::from(fig.height));
    let xs = fig.x.scale;

    check_range(fig.x, "x", "")?;
    for p in &fig.panels {
        check_range(p.y, "y", &p.of)?;
    }
    for p in &fig.panels {
        if p.series.is_empty() && p.bands.is_empty() && p.markers.is_empty() {
            return Err(PlotError::Empty {
                what: p.what.clone(),
            });
        }
        if !p.data().any(|(x, y)| valid(xs, x) && valid(p.y.scale, y)) {
            return Err(PlotError::NoDrawableData {
                what: p.what.clone(),
                axes: format!("x: {}, y: {}", scale_name(xs), scale_name(p.y.scale)),
            });
        }
    }

    // Vertical layout, legend first (it decides the margins).
    let top =
        PAD + if fig.title.is_empty() {
            0.0
        } else {
            FS_TITLE * 1.25 + 8.0
        } + if fig.note.is_empty() {
            0.0
        } else {
            FS_NOTE * 1.3 + 4.0
        };
    let entries = legend_entries(&fig.panels);
    let legend = match fig.legend {
        _ if entries.is_empty() => None,
        LegendPosition::Hidden => None,
        LegendPosition::Below => Some(legend_below(&entries, w)),
        LegendPosition::Right => {
            let right = legend_right(&entries);
            let rows = panel_rows(fig, top, PAD + X_AXIS_H);
            let plot_h = rows.last().map_or(0.0, |r| r.0 + r.1) - rows.first().map_or(0.0, |r| r.0);
            if right.width > 0.3 * w || right.height > plot_h + X_AXIS_H {
                Some(legend_below(&entries, w))
            } else {
                Some(right)
            }
        }
    };
    let below_h = match &legend {
        Some(l) if l.position == LegendPosition::Below => l.height + 6.0,
        _ => 0.0,
    };
    let rows = panel_rows(fig, top, PAD + X_AXIS_H + below_h);
    if rows.iter().any(|r| r.1 < MIN_PLOT_HEIGHT) {
        return Err(PlotError::InvalidSize {
            width: fig.width,
            height: fig.height,
            reason: format!(
                "too small for {} panel(s) with their labels and legend: each plot area would be {:.0} px high (at least {MIN_PLOT_HEIGHT} needed)",
                fig.panels.len(),
                rows[0].1
            ),
        });
    }
    let legend_right_w = match &legend {
        Some(l) if l.position == LegendPosition::Right => l.width + LEGEND_GAP,
        _ => 0.0,
    };
    let right_margin = PAD + 16.0 + legend_right_w;

    // The x range: explicit, or over the data of every panel.
    let approx_width = (w - 2.0 * PAD - 70.0 - legend_right_w).max(MIN_PLOT_WIDTH);
    let x_auto = match fig.x.range {
        Some((min, max)) => crate::ticks::AutoRange {
            min,
            max,
            step: None,
        },
        None => {
            let data = fig.panels.iter().flat_map(|p| {
                p.data()
                    .filter(|&(x, y)| valid(xs, x) && valid(p.y.scale, y))
                    .map(|(x, _)| x)
            });
            let refs = fig
                .panels
                .iter()
                .flat_map(|p| reference_values(p.references, true))
                .filter(|&v| valid(xs, v));
            // Non-empty: every panel has a valid point.
            let (lo, hi) = extent(data.chain(refs)).unwrap_or((1.0, 10.0));
            auto_range(xs, lo, hi, approx_width, Orientation::Horizontal)
        }
    };
    let mut x_map = AxisMap::new(xs, x_auto.min, x_auto.max);
    x_map.preferred_step = x_auto.step;

    // y ranges and ticks, per panel.
    let mut y_maps = Vec::with_capacity(fig.panels.len());
    let mut y_ticks = Vec::with_capacity(fig.panels.len());
    for (p, row) in fig.panels.iter().zip(&rows) {
        let ys = p.y.scale;
        let range = match p.y.range {
            Some((min, max)) => crate::ticks::AutoRange {
                min,
                max,
                step: None,
            },
            None => {
                let valid_pts: Vec<Point> = p
                    .data()
                    .filter(|&(x, y)| valid(xs, x) && valid(ys, y))
                    .collect();
                let visible: Vec<f64> = valid_pts
                    .iter()
                    .filter(|&&(x, _)| fig.x.range.is_none() || x_map.contains(x))
                    .map(|&(_, y)| y)
                    .collect();
                let ys_used: Vec<f64> = if visible.is_empty() {
                    valid_pts.iter().map(|&(_, y)| y).collect()
                } else {
                    visible
                };
                let refs = reference_values(p.references, false)
                    .into_iter()
                    .filter(|&v| valid(ys, v));
                let (lo, hi) = extent(ys_used.into_iter().chain(refs)).unwrap_or((1.0, 10.0));
                auto_range(ys, lo, hi, row.1, Orientation::Vertical)
            }
        };
        let mut map = AxisMap::new(ys, range.min, range.max);
        map.preferred_step = range.step;
        y_ticks.push(ticks(&map, row.1, Orientation::Vertical, FS_TICK));
        y_maps.push(map);
    }

    // Horizontal layout.
    let widest_y_label = y_ticks
        .iter()
        .flatten()
        .filter_map(|t| t.label.as_ref())
        .map(|l| l.width(FS_TICK))
        .fold(0.0, f64::max);
    let any_y_label = fig.panels.iter().any(|p| !p.y.label.is_empty());
    let left =
        PAD + if any_y_label { FS_AXIS + 8.0 } else { 0.0 } + widest_y_label + 4.0 + TICK_MAJOR;
    let plot_w = w - left - right_margin;
    if plot_w < MIN_PLOT_WIDTH {
        return Err(PlotError::InvalidSize {
            width: fig.width,
            height: fig.height,
            reason: format!(
                "too narrow for the labels and legend: the plot area would be {plot_w:.0} px wide (at least {MIN_PLOT_WIDTH} needed)"
            ),
        });
    }
    let x_ticks = ticks(&x_map, plot_w, Orientation::Horizontal, FS_TICK);

    // Output.
    let mut id_hash = fnv1a(fig.title.bytes(), FNV_OFFSET);
    id_hash = fnv1a(
        fig.width
            .to_le_bytes()
            .into_iter()
            .chain(fig.height.to_le_bytes()),
        id_hash,
    );
    for p in &fig.panels {
        id_hash = fnv1a(p.title.bytes().chain(p.y.label.bytes()), id_hash);
        for s in p.series {
            id_hash = fnv1a(s.label.bytes().chain(s.points.len().to_le_bytes()), id_hash);
        }
    }
    let id = format!("sp{id_hash:08x}");

    let mut svg = Svg::default();
    let _ = writeln!(svg.out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        svg.out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" font-family=\"{2}\" font-size=\"{3}\">",
        fig.width,
        fig.height,
        FONT_FAMILY,
        coord(FS_TICK)
    );
    if !fig.title.is_empty() {
        let _ = writeln!(svg.out, "<title>{}</title>", escape(fig.title));
    }
    let _ = writeln!(
        svg.out,
        "<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>",
        fig.width, fig.height
    );

    let rects: Vec<Rect> = rows
        .iter()
        .map(|&(y, ph)| Rect {
            x0: left,
            y0: y,
            x1: left + plot_w,
            y1: y + ph,
        })
        .collect();
    let _ = writeln!(svg.out, "<defs>");
    for (i, r) in rects.iter().enumerate() {
        let _ = writeln!(
            svg.out,
            "<clipPath id=\"{id}-clip{i}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
            coord(r.x0),
            coord(r.y0),
            coord(r.width()),
            coord(r.height())
        );
    }
    let _ = writeln!(svg.out, "</defs>");

    if !fig.title.is_empty() {
        let bold = 1.12;
        let t = truncate_to_width(fig.title, FS_TITLE * bold, w - 2.0 * PAD);
        svg.text(
            w / 2.0,
            PAD + FS_TITLE * 0.95,
            FS_TITLE,
            "middle",
            " font-weight=\"bold\" class=\"title\"",
            &Label::plain(t),
        );
    }

    if !fig.note.is_empty() {
        let t = truncate_to_width(fig.note, FS_NOTE, w - 2.0 * PAD);
        let title_h = if fig.title.is_empty() {
            0.0
        } else {
            FS_TITLE * 1.25 + 8.0
        };
        svg.text(
            w / 2.0,
            PAD + title_h + FS_NOTE * 0.95,
            FS_NOTE,
            "middle",
            " fill=\"#555555\" font-style=\"italic\" class=\"note\"",
            &Label::plain(t),
        );
    }

    let last = fig.panels.len() - 1;
    for (i, p) in fig.panels.iter().enumerate() {
        let ctx = PanelCtx {
            rect: rects[i],
            x: &x_map,
            y: &y_maps[i],
            clip: format!("{id}-clip{i}"),
        };
        draw_panel(&mut svg, p, &ctx, &x_ticks, &y_ticks[i], i == last, fig.x);
    }

    if let Some(l) = &legend {
        draw_legend(&mut svg, l, &rects, w, h);
    }
    let _ = writeln!(svg.out, "</svg>");
    Ok(svg.out)
}

struct PanelCtx<'a> {
    rect: Rect,
    x: &'a AxisMap,
    y: &'a AxisMap,
    clip: String,
}

impl PanelCtx<'_> {
    fn px(&self, x: f64) -> Option<f64> {
        self.x.unit(x).map(|u| self.rect.x0 + u * self.rect.width())
    }

    fn py(&self, y: f64) -> Option<f64> {
        self.y
            .unit(y)
            .map(|u| self.rect.y1 - u * self.rect.height())
    }

    fn point(&self, (x, y): Point) -> Option<Point> {
        Some((self.px(x)?, self.py(y)?))
    }
}

#[derive(Default)]
struct Svg {
    out: String,
}

impl Svg {
    #[allow(clippy::too_many_arguments)]
    fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &str, width: f64, extra: &str) {
        let _ = writeln!(
            self.out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{stroke}\" stroke-width=\"{}\"{extra}/>",
            coord(x1),
            coord(y1),
            coord(x2),
            coord(y2),
            coord(width)
        );
    }

    /// A text element; `extra` holds further attributes (with a leading space).
    fn text(&mut self, x: f64, y: f64, font_size: f64, anchor: &str, extra: &str, label: &Label) {
        let _ = write!(
            self.out,
            "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\"{extra}>{}",
            coord(x),
            coord(y),
            coord(font_size),
            escape(&label.text)
        );
        if let Some(sup) = &label.sup {
            let _ = write!(
                self.out,
                "<tspan dy=\"{}\" font-size=\"{}\">{}</tspan>",
                coord(-0.42 * font_size),
                coord(font_size * SUP_SCALE),
                escape(sup)
            );
        }
        let _ = writeln!(self.out, "</text>");
    }
}

fn dash(style: LineStyle) -> &'static str {
    match style {
        LineStyle::Solid => "",
        LineStyle::Dashed => " stroke-dasharray=\"7 4\"",
        LineStyle::Dotted => " stroke-dasharray=\"0.5 3.8\" stroke-linecap=\"round\"",
        LineStyle::DashDot => " stroke-dasharray=\"8 3.5 0.5 3.5\" stroke-linecap=\"round\"",
    }
}

fn path_data(pieces: &[Vec<Point>], close: bool) -> String {
    let mut d = String::new();
    for piece in pieces {
        for (j, &(x, y)) in piece.iter().enumerate() {
            let _ = write!(
                d,
                "{}{} {}",
                if j == 0 { "M" } else { "L" },
                coord(x),
                coord(y)
            );
        }
        if close {
            d.push('Z');
        }
    }
    d
}

/// Pixel runs of consecutive drawable points (an undrawable point splits the line).
fn pixel_runs(ctx: &PanelCtx<'_>, points: &[Point]) -> Vec<Vec<Point>> {
    let mut runs = Vec::new();
    let mut run = Vec::new();
    for &p in points {
        match ctx.point(p) {
            Some(q) => run.push(q),
            None => {
                if !run.is_empty() {
                    runs.push(std::mem::take(&mut run));
                }
            }
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// A polyline, clipped; isolated points become dots.
fn draw_polyline(
    svg: &mut Svg,
    ctx: &PanelCtx<'_>,
    points: &[Point],
    stroke: &str,
    width: f64,
    extra: &str,
    class: &str,
) {
    let mut pieces = Vec::new();
    let mut dots = Vec::new();
    for run in pixel_runs(ctx, points) {
        if run.len() == 1 {
            if ctx.rect.contains(run[0]) {
                dots.push(run[0]);
            }
        } else {
            pieces.extend(clip_polyline(&ctx.rect, &run));
        }
    }
    if !pieces.is_empty() {
        let _ = writeln!(
            svg.out,
            "<path class=\"{class}\" d=\"{}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{extra}/>",
            path_data(&pieces, false),
            coord(width)
        );
    }
    for (x, y) in dots {
        let _ = writeln!(
            svg.out,
            "<circle class=\"{class}\" cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{stroke}\"/>",
            coord(x),
            coord(y),
            coord(width)
        );
    }
}

fn draw_panel(
    svg: &mut Svg,
    p: &PanelIn<'_>,
    ctx: &PanelCtx<'_>,
    x_ticks: &[Tick],
    y_ticks: &[Tick],
    bottom: bool,
    x_axis: &Axis,
) {
    let r = ctx.rect;
    let _ = writeln!(svg.out, "<g class=\"panel\">");

    if !p.title.is_empty() {
        let t = truncate_to_width(p.title, FS_PANEL * 1.12, r.width());
        svg.text(
            r.x0,
            r.y0 - 6.0,
            FS_PANEL,
            "start",
            " font-weight=\"bold\" class=\"panel-title\"",
            &Label::plain(t),
        );
    }

    // Reference spans under everything else.
    for reference in p.references {
        let rect = match *reference {
            Reference::XSpan { from, to, .. } => match (ctx.px(from), ctx.px(to)) {
                (Some(a), Some(b)) => Some((a.min(b).max(r.x0), r.y0, a.max(b).min(r.x1), r.y1)),
                _ => None,
            },
            Reference::YSpan { from, to, .. } => match (ctx.py(from), ctx.py(to)) {
                (Some(a), Some(b)) => Some((r.x0, a.min(b).max(r.y0), r.x1, a.max(b).min(r.y1))),
                _ => None,
            },
            _ => None,
        };
        if let Some((x0, y0, x1, y1)) = rect {
            if x1 > x0 && y1 > y0 {
                let _ = writeln!(
                    svg.out,
                    "<rect class=\"span\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#000000\" fill-opacity=\"{SPAN_OPACITY}\"/>",
                    coord(x0),
                    coord(y0),
                    coord(x1 - x0),
                    coord(y1 - y0)
                );
            }
        }
    }

    // Grid: minor lines first.
    for major in [false, true] {
        let (color, width) = if major {
            (GRID_MAJOR, 0.8)
        } else {
            (GRID_MINOR, 0.6)
        };
        for t in x_ticks.iter().filter(|t| t.major == major) {
            if let Some(x) = ctx.px(t.value) {
                svg.line(x, r.y0, x, r.y1, color, width, "");
            }
        }
        for t in y_ticks.iter().filter(|t| t.major == major) {
            if let Some(y) = ctx.py(t.value) {
                svg.line(r.x0, y, r.x1, y, color, width, "");
            }
        }
    }

    let _ = writeln!(svg.out, "<g clip-path=\"url(#{})\">", ctx.clip);
    // Bands.
    for (i, band) in p.bands.iter().enumerate() {
        let color = band_color(band, i).hex();
        let upper: Vec<Point> = band.upper.iter().filter_map(|&q| ctx.point(q)).collect();
        let lower: Vec<Point> = band.lower.iter().filter_map(|&q| ctx.point(q)).collect();
        if upper.len() >= 2 && lower.len() >= 2 {
            let polygon: Vec<Point> = upper.iter().chain(lower.iter().rev()).copied().collect();
            let clipped = clip_polygon(&r, &polygon);
            if clipped.len() >= 3 {
                let _ = writeln!(
                    svg.out,
                    "<path class=\"band\" d=\"{}\" fill=\"{color}\" fill-opacity=\"{BAND_OPACITY}\" stroke=\"none\"/>",
                    path_data(&[clipped], true)
                );
            }
        }
        for edge in [&band.lower, &band.upper] {
            draw_polyline(svg, ctx, edge, &color, 0.8, "", "band-edge");
        }
    }
    // Reference lines.
    for reference in p.references {
        let extra = " stroke-dasharray=\"12 4\" class=\"reference\"";
        match *reference {
            Reference::XLine { x, .. } => {
                if let Some(px) = ctx.px(x).filter(|&v| v >= r.x0 && v <= r.x1) {
                    svg.line(px, r.y0, px, r.y1, REFERENCE_GREY, 1.1, extra);
                }
            }
            Reference::YLine { y, .. } => {
                if let Some(py) = ctx.py(y).filter(|&v| v >= r.y0 && v <= r.y1) {
                    svg.line(r.x0, py, r.x1, py, REFERENCE_GREY, 1.1, extra);
                }
            }
            _ => {}
        }
    }
    // Series.
    for (i, s) in p.series.iter().enumerate() {
        let (color, style) = series_style(s, i);
        draw_polyline(
            svg,
            ctx,
            &s.points,
            &color.hex(),
            LINE_WIDTH,
            dash(style),
            "series",
        );
    }
    let _ = writeln!(svg.out, "</g>");

    // Frame.
    let _ = writeln!(
        svg.out,
        "<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#000000\" stroke-width=\"1\"/>",
        coord(r.x0),
        coord(r.y0),
        coord(r.width()),
        coord(r.height())
    );

    // Tick marks and labels.
    let any_sup = x_ticks
        .iter()
        .any(|t| t.label.as_ref().is_some_and(|l| l.sup.is_some()));
    let x_label_y = r.y1 + TICK_MAJOR + 3.0 + FS_TICK * 0.78 + if any_sup { 3.0 } else { 0.0 };
    for t in x_ticks {
        let Some(x) = ctx.px(t.value) else { continue };
        let len = if t.label.is_some() || t.major {
            TICK_MAJOR
        } else {
            TICK_MINOR
        };
        svg.line(x, r.y1, x, r.y1 + len, "#000000", 0.8, "");
        if bottom {
            if let Some(label) = &t.label {
                svg.text(x, x_label_y, FS_TICK, "middle", " class=\"tick\"", label);
            }
        }
    }
    for t in y_ticks {
        let Some(y) = ctx.py(t.value) else { continue };
        let len = if t.label.is_some() || t.major {
            TICK_MAJOR
        } else {
            TICK_MINOR
        };
        svg.line(r.x0 - len, y, r.x0, y, "#000000", 0.8, "");
        if let Some(label) = &t.label {
            svg.text(
                r.x0 - TICK_MAJOR - 4.0,
                y + 0.35 * FS_TICK,
                FS_TICK,
                "end",
                " class=\"tick\"",
                label,
            );
        }
    }

    // Axis labels.
    if bottom && !x_axis.label.is_empty() {
        let t = truncate_to_width(&x_axis.label, FS_AXIS, r.width());
        let y = r.y1 + X_AXIS_H - 4.0 - FS_AXIS * 0.2;
        svg.text(
            r.x0 + r.width() / 2.0,
            y,
            FS_AXIS,
            "middle",
            " class=\"axis-label\"",
            &Label::plain(t),
        );
    }
    if !p.y.label.is_empty() {
        let t = truncate_to_width(&p.y.label, FS_AXIS, r.height());
        let (x, y) = (PAD + FS_AXIS * 0.8, r.y0 + r.height() / 2.0);
        svg.text(
            0.0,
            0.0,
            FS_AXIS,
            "middle",
            &format!(
                " class=\"axis-label\" transform=\"translate({} {}) rotate(-90)\"",
                coord(x),
                coord(y)
            ),
            &Label::plain(t),
        );
    }

    // Markers on top, their labels where no line crosses them (labels.rs).
    let segments = panel_segments(p, ctx);
    let mut taken: Vec<Rect> = Vec::new();
    let mut placed: Vec<(Point, Label)> = Vec::new();
    for m in p.markers {
        if !(ctx.x.contains(m.x) && ctx.y.contains(m.y)) {
            continue;
        }
        let Some((cx, cy)) = ctx.point((m.x, m.y)) else {
            continue;
        };
        let _ = writeln!(
            svg.out,
            "<circle class=\"marker\" cx=\"{}\" cy=\"{}\" r=\"{MARKER_R}\" fill=\"#ffffff\" stroke=\"#000000\" stroke-width=\"1.6\"/>",
            coord(cx),
            coord(cy)
        );
        let _ = writeln!(
            svg.out,
            "<circle cx=\"{}\" cy=\"{}\" r=\"1.3\" fill=\"#000000\"/>",
            coord(cx),
            coord(cy)
        );
        taken.push(Rect {
            x0: cx - MARKER_R - 1.0,
            y0: cy - MARKER_R - 1.0,
            x1: cx + MARKER_R + 1.0,
            y1: cy + MARKER_R + 1.0,
        });
        if m.label.is_empty() {
            continue;
        }
        let label = Label::plain(truncate_to_width(&m.label, FS_MARKER, r.width() - 14.0));
        let (w, h) = label_box_size(&label);
        let (b, ring) = labels::place((cx, cy), w, h, &r, &segments, &taken);
        taken.push(b);
        if ring > 0 {
            // A label away from its marker: a thin leader line from the circle's edge.
            let (ex, ey) = labels::nearest_point(&b, (cx, cy));
            let (dx, dy) = (ex - cx, ey - cy);
            let len = dx.hypot(dy);
            if len > MARKER_R + 1.0 {
                let (sx, sy) = (cx + dx / len * MARKER_R, cy + dy / len * MARKER_R);
                svg.line(sx, sy, ex, ey, "#000000", 0.7, " class=\"leader\"");
            }
        }
        // Text starts at the box's left edge, its baseline above the descenders.
        let (tx, ty) = (b.x0, b.y1 - LABEL_DESCENT * FS_MARKER);
        placed.push(((tx, ty), label));
    }
    // After every circle, so that no marker covers a label.
    for ((tx, ty), label) in placed {
        svg.text(
            tx,
            ty,
            FS_MARKER,
            "start",
            " fill=\"#ffffff\" stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\" aria-hidden=\"true\"",
            &label,
        );
        svg.text(
            tx,
            ty,
            FS_MARKER,
            "start",
            " class=\"marker-label\"",
            &label,
        );
    }
    let _ = writeln!(svg.out, "</g>");
}

/// Radius of a marker's circle (px).
const MARKER_R: f64 = 4.5;
/// Height of a label's ascent and descent over its font size (DejaVu Sans: ascender 0.76,
/// descender 0.24 em), so that the box holds every glyph.
const LABEL_ASCENT: f64 = 0.76;
const LABEL_DESCENT: f64 = 0.24;

/// Width and height (px) of a marker label's box.
fn label_box_size(label: &Label) -> (f64, f64) {
    (
        label.width(FS_MARKER),
        (LABEL_ASCENT + LABEL_DESCENT) * FS_MARKER,
    )
}

/// Every line segment drawn in the panel's plot area (px): the series and band edges as
/// clipped, and the reference lines.
fn panel_segments(p: &PanelIn<'_>, ctx: &PanelCtx<'_>) -> Vec<(Point, Point)> {
    let r = ctx.rect;
    let mut out = Vec::new();
    let mut add = |points: &[Point]| {
        for run in pixel_runs(ctx, points) {
            for piece in clip_polyline(&r, &run) {
                out.extend(piece.windows(2).map(|w| (w[0], w[1])));
            }
        }
    };
    for s in p.series {
        add(&s.points);
    }
    for b in p.bands {
        add(&b.lower);
        add(&b.upper);
    }
    for reference in p.references {
        match *reference {
            Reference::XLine { x, .. } => {
                if let Some(px) = ctx.px(x).filter(|&v| v >= r.x0 && v <= r.x1) {
                    out.push(((px, r.y0), (px, r.y1)));
                }
            }
            Reference::YLine { y, .. } => {
                if let Some(py) = ctx.py(y).filter(|&v| v >= r.y0 && v <= r.y1) {
                    out.push(((r.x0, py), (r.x1, py)));
                }
            }
            _ => {}
        }
    }
    out
}

fn draw_swatch(svg: &mut Svg, swatch: &Swatch, x: f64, cy: f64) {
    let x1 = x + LEGEND_SWATCH;
    match swatch {
        Swatch::Line(color, style) => {
            svg.line(x, cy, x1, cy, &color.hex(), LINE_WIDTH, dash(*style))
        }
        Swatch::ReferenceLine => svg.line(
            x,
            cy,
            x1,
            cy,
            REFERENCE_GREY,
            1.1,
            " stroke-dasharray=\"12 4\"",
        ),
        Swatch::Fill(color) => {
            let c = color.hex();
            let _ = writeln!(
                svg.out,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"10\" fill=\"{c}\" fill-opacity=\"{BAND_OPACITY}\" stroke=\"{c}\" stroke-width=\"0.8\"/>",
                coord(x),
                coord(cy - 5.0),
                coord(LEGEND_SWATCH)
            );
        }
        Swatch::ReferenceSpan => {
            let _ = writeln!(
                svg.out,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"10\" fill=\"#000000\" fill-opacity=\"{SPAN_OPACITY}\" stroke=\"#999999\" stroke-width=\"0.5\"/>",
                coord(x),
                coord(cy - 5.0),
                coord(LEGEND_SWATCH)
            );
        }
    }
}

fn draw_legend(svg: &mut Svg, l: &LegendLayout, rects: &[Rect], w: f64, h: f64) {
    let (x0, y0) = match l.position {
        LegendPosition::Below => {
            let plot = rects[0];
            let centred = plot.x0 + (plot.width() - l.width) / 2.0;
            (
                centred.max(PAD).min(w - PAD - l.width).max(0.0),
                h - PAD - l.height,
            )
        }
        _ => (rects[0].x1 + LEGEND_GAP, rects[0].y0),
    };
    let _ = writeln!(svg.out, "<g class=\"legend\">");
    let _ = writeln!(
        svg.out,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#ffffff\" stroke=\"#b0b0b0\" stroke-width=\"0.8\"/>",
        coord(x0),
        coord(y0),
        coord(l.width),
        coord(l.height)
    );
    for (j, e) in l.entries.iter().enumerate() {
        let (col, row) = (j % l.columns, j / l.columns);
        let x = x0 + LEGEND_INSET + col as f64 * l.column_width;
        let cy = y0 + 4.0 + LEGEND_ROW * (row as f64 + 0.5);
        draw_swatch(svg, &e.swatch, x, cy);
        svg.text(
            x + LEGEND_SWATCH + 6.0,
            cy + 0.35 * FS_LEGEND,
            FS_LEGEND,
            "start",
            " class=\"legend-label\"",
            &Label::plain(e.label.clone()),
        );
    }
    let _ = writeln!(svg.out, "</g>");
}
