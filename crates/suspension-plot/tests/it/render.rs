//! Rendering tests, all in memory: the SVG is parsed by the strict reader in `support`
//! and checked for structure, text, geometry and errors.

use crate::support::{parse_ok, path_points, plot_rects, texts_with_class, Element};
use suspension_plot::{
    render_figure_svg, render_svg, Axis, Band, Chart, Color, Figure, LegendPosition, LineStyle,
    Marker, Panel, PlotError, Reference, Series,
};

const MINUS: char = '\u{2212}';

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// A frequency-response-like chart: three "controllers" over 0.5–20 Hz.
fn bode_chart() -> Chart {
    let f = log_grid(0.5, 20.0, 200);
    let mut chart = Chart::new(
        "Body acceleration",
        Axis::log10("frequency (Hz)").with_range(1.0, 15.0),
        Axis::linear("magnitude (dB)"),
    );
    for (k, label) in ["passive", "LQR", "frequency-shaped LQR"]
        .iter()
        .enumerate()
    {
        let damping = 0.2 + 0.25 * k as f64;
        chart.series.push(Series::new(
            *label,
            f.iter()
                .map(|&x| {
                    let r = x / 1.5;
                    (
                        x,
                        -10.0 * ((1.0 - r * r).powi(2) + (2.0 * damping * r).powi(2)).log10(),
                    )
                })
                .collect(),
        ));
    }
    chart
        .markers
        .push(Marker::new(2.12, 0.0, "invariant point"));
    chart
}

fn simple_chart(points: Vec<(f64, f64)>) -> Chart {
    let mut chart = Chart::new("t", Axis::linear("x (s)"), Axis::linear("y (m)"));
    chart.series.push(Series::new("s", points));
    chart
}

fn render_ok(chart: &Chart) -> (String, Element) {
    let svg = render_svg(chart).unwrap_or_else(|e| panic!("render failed: {e}"));
    let root = parse_ok(&svg);
    (svg, root)
}

fn series_paths(root: &Element) -> Vec<Vec<Vec<(f64, f64)>>> {
    root.find_all("path")
        .into_iter()
        .filter(|p| p.has_class("series"))
        .map(|p| path_points(p.attr("d").unwrap()))
        .collect()
}

fn inside(rect: (f64, f64, f64, f64), (x, y): (f64, f64)) -> bool {
    let tol = 0.011; // coordinates are printed with two decimals
    x >= rect.0 - tol
        && x <= rect.0 + rect.2 + tol
        && y >= rect.1 - tol
        && y <= rect.1 + rect.3 + tol
}

fn tick_labels(root: &Element) -> Vec<String> {
    texts_with_class(root, "tick")
}

/// Horizontal pixel positions of the vertical grid lines (x ticks) of the first panel.
fn vertical_grid_xs(root: &Element) -> Vec<f64> {
    let rect = plot_rects(root)[0];
    let mut xs: Vec<f64> = root
        .find_all("line")
        .into_iter()
        .filter(|l| l.attr("class").is_none())
        .filter(|l| {
            l.num("x1") == l.num("x2") && l.num("y1") == rect.1 && l.num("y2") == rect.1 + rect.3
        })
        .map(|l| l.num("x1"))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

#[test]
fn output_is_well_formed_svg() {
    let (svg, root) = render_ok(&bode_chart());
    assert!(svg.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg "));
    assert_eq!(root.name, "svg");
    assert_eq!(root.attr("xmlns"), Some("http://www.w3.org/2000/svg"));
    assert_eq!(root.attr("width"), Some("800"));
    assert_eq!(root.attr("height"), Some("500"));
    assert_eq!(root.attr("viewBox"), Some("0 0 800 500"));
    // every clip-path reference points at a defined clip path
    let ids: Vec<&str> = root
        .find_all("clipPath")
        .iter()
        .map(|c| c.attr("id").unwrap())
        .collect();
    let uses: Vec<&Element> = root
        .descendants()
        .into_iter()
        .filter(|e| e.attr("clip-path").is_some())
        .collect();
    assert!(!uses.is_empty());
    for u in uses {
        let r = u.attr("clip-path").unwrap();
        let id = r.trim_start_matches("url(#").trim_end_matches(')');
        assert!(ids.contains(&id), "{r} not defined");
    }
}

#[test]
fn the_checker_rejects_malformed_documents() {
    for bad in [
        "<svg><g></svg>",
        "<svg a=\"1\" a=\"2\"/>",
        "<svg>a & b</svg>",
        "<svg>a > b</svg>",
        "<svg a=1/>",
        "<svg/><svg/>",
        "<svg>",
        "<svg>&nbsp;</svg>",
    ] {
        assert!(crate::support::parse(bad).is_err(), "accepted {bad:?}");
    }
    assert!(crate::support::parse("<svg a='x'><g>t &amp; &#x3c;</g><!-- c --></svg>").is_ok());
}

#[test]
fn title_axis_labels_and_legend_text_are_present() {
    let (_, root) = render_ok(&bode_chart());
    assert_eq!(texts_with_class(&root, "title"), ["Body acceleration"]);
    assert_eq!(root.find_all("title")[0].text(), "Body acceleration");
    assert_eq!(
        texts_with_class(&root, "axis-label"),
        ["frequency (Hz)", "magnitude (dB)"]
    );
    assert_eq!(
        texts_with_class(&root, "legend-label"),
        ["passive", "LQR", "frequency-shaped LQR"]
    );
    // the y label is rotated
    let y_label = root.with_class("axis-label")[1];
    assert!(y_label.attr("transform").unwrap().contains("rotate(-90)"));
}

#[test]
fn xml_special_characters_are_escaped() {
    let tricky = "a<b & c>d \"q\" 'a'";
    let mut chart = simple_chart(vec![(0.0, 0.0), (1.0, 1.0)]);
    chart.title = tricky.into();
    chart.x.label = format!("x {tricky}");
    chart.series[0].label = format!("s {tricky}");
    chart
        .markers
        .push(Marker::new(0.5, 0.5, format!("m {tricky}")));
    chart.references.push(Reference::YLine {
        y: 0.5,
        label: format!("r {tricky}"),
    });
    let (svg, root) = render_ok(&chart);
    assert!(svg.contains("a&lt;b &amp; c&gt;d &quot;q&quot; &apos;a&apos;"));
    assert!(!svg.contains(tricky));
    assert_eq!(texts_with_class(&root, "title"), [tricky]);
    assert_eq!(root.find_all("title")[0].text(), tricky);
    let legend = texts_with_class(&root, "legend-label");
    assert_eq!(legend, [format!("s {tricky}"), format!("r {tricky}")]);
    assert_eq!(
        texts_with_class(&root, "marker-label"),
        [format!("m {tricky}")]
    );
    assert_eq!(
        texts_with_class(&root, "axis-label")[0],
        format!("x {tricky}")
    );
}

#[test]
fn control_characters_do_not_break_the_xml() {
    let mut chart = simple_chart(vec![(0.0, 0.0), (1.0, 1.0)]);
    chart.series[0].label = "line\nbreak\u{1}bell".into();
    let (_, root) = render_ok(&chart);
    assert_eq!(texts_with_class(&root, "legend-label"), ["line break bell"]);
}

#[test]
fn log_axis_ticks_for_the_1_to_15_hz_range() {
    let (_, root) = render_ok(&bode_chart());
    let labels = tick_labels(&root);
    for l in ["1", "2", "5", "10"] {
        assert!(labels.iter().any(|t| t == l), "missing {l} in {labels:?}");
    }
    // grid lines at 1, 2, ..., 10 (decade plus minor ticks 2..9), none at 15
    let rect = plot_rects(&root)[0];
    let xs = vertical_grid_xs(&root);
    assert_eq!(xs.len(), 10, "{xs:?}");
    let expected: Vec<f64> = (1..=10)
        .map(|m| rect.0 + rect.2 * (m as f64).log10() / 15f64.log10())
        .collect();
    for (x, e) in xs.iter().zip(&expected) {
        assert!((x - e).abs() < 0.011, "grid at {x}, expected {e}");
    }
    // 1 is at the left edge of the plot area
    assert!((xs[0] - rect.0).abs() < 0.011);
}

#[test]
fn log_axis_over_many_decades_uses_powers_of_ten() {
    let n = log_grid(0.01, 10.0, 50);
    let mut chart = Chart::new("PSD", Axis::log10("n (cycles/m)"), Axis::log10("Gd (m³)"));
    chart.series.push(Series::new(
        "road",
        n.iter()
            .map(|&x| (x, 2.56e-4 * (x / 0.1).powi(-2)))
            .collect(),
    ));
    let (_, root) = render_ok(&chart);
    let ticks = root.with_class("tick");
    let powers: Vec<String> = ticks
        .iter()
        .filter(|t| !t.find_all("tspan").is_empty())
        .map(|t| t.text())
        .collect();
    // y: 10⁻⁸ … 10⁻¹ (text "10", superscript exponent)
    for e in 1..=8 {
        let want = format!("10{MINUS}{e}");
        assert!(powers.contains(&want), "missing {want} in {powers:?}");
    }
    let tspan = ticks
        .iter()
        .flat_map(|t| t.find_all("tspan"))
        .next()
        .unwrap();
    assert!(tspan.num("dy") < 0.0, "superscript is raised");
    // x: plain decimals 0.01 … 10
    let labels = tick_labels(&root);
    for l in ["0.01", "0.1", "1", "10"] {
        assert!(labels.iter().any(|t| t == l), "missing {l} in {labels:?}");
    }
}

#[test]
fn linear_ticks_are_nice_numbers() {
    let pts: Vec<(f64, f64)> = (0..=100)
        .map(|i| {
            let t = i as f64 * 0.05;
            (t, -38.2 + 40.3 * (t / 5.0).powi(2))
        })
        .collect();
    let (_, root) = render_ok(&simple_chart(pts));
    let labels = tick_labels(&root);
    let values: Vec<f64> = labels
        .iter()
        .map(|l| l.replace(MINUS, "-").parse::<f64>().unwrap())
        .collect();
    // x labels first (0 … 5), then y labels
    let split = values.iter().position(|&v| v == 5.0).unwrap() + 1;
    for axis in [&values[..split], &values[split..]] {
        assert!(axis.len() >= 4, "{labels:?}");
        let step = axis[1] - axis[0];
        let mantissa = step / 10f64.powf(step.log10().floor());
        assert!(
            [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
            "step {step} in {labels:?}"
        );
        for w in axis.windows(2) {
            assert!((w[1] - w[0] - step).abs() < 1e-9 * step.abs().max(1.0));
        }
    }
    // the automatic y range encloses the data at tick values
    assert_eq!(values[split], -40.0);
    assert!(
        labels.iter().any(|l| l.starts_with(MINUS)),
        "typographic minus"
    );
}

#[test]
fn markers_are_drawn_with_their_labels() {
    let (_, root) = render_ok(&bode_chart());
    let markers = root.with_class("marker");
    assert_eq!(markers.len(), 1);
    assert_eq!(texts_with_class(&root, "marker-label"), ["invariant point"]);
    let rect = plot_rects(&root)[0];
    let cx = markers[0].num("cx");
    let expected = rect.0 + rect.2 * 2.12f64.log10() / 15f64.log10();
    assert!((cx - expected).abs() < 0.011, "{cx} vs {expected}");
}

#[test]
fn a_marker_outside_the_range_is_not_drawn() {
    let mut chart = bode_chart();
    chart.markers = vec![
        Marker::new(30.0, 0.0, "outside"),
        Marker::new(f64::NAN, 0.0, "nan"),
    ];
    let (_, root) = render_ok(&chart);
    assert!(root.with_class("marker").is_empty());
    assert!(texts_with_class(&root, "marker-label").is_empty());
}

#[test]
fn lines_are_clipped_to_the_plot_area() {
    let mut chart = simple_chart(vec![
        (0.0, 1.0),
        (1.0, 1e6),
        (2.0, 2.0),
        (3.0, -50.0),
        (4.0, 3.0),
    ]);
    chart.x.range = Some((0.0, 4.0));
    chart.y.range = Some((0.0, 10.0));
    let (_, root) = render_ok(&chart);
    let rect = plot_rects(&root)[0];
    let paths = series_paths(&root);
    assert_eq!(paths.len(), 1);
    // leaving the top and the bottom splits the line into three visible pieces
    assert_eq!(paths[0].len(), 3, "{:?}", paths[0]);
    for piece in &paths[0] {
        for &p in piece {
            assert!(inside(rect, p), "{p:?} outside {rect:?}");
        }
    }
    // the pieces end on the frame
    let top = rect.1;
    assert!((paths[0][0].last().unwrap().1 - top).abs() < 0.011);
    // and the group is clipped as well
    let clipped = root
        .find_all("g")
        .into_iter()
        .any(|g| g.attr("clip-path").is_some() && !g.with_class("series").is_empty());
    assert!(clipped);
}

#[test]
fn non_finite_points_split_the_line() {
    let (svg, root) = render_ok(&simple_chart(vec![
        (0.0, 0.0),
        (1.0, 1.0),
        (2.0, f64::NAN),
        (3.0, 1.0),
        (f64::INFINITY, 2.0),
        (4.0, 2.0),
        (5.0, f64::NEG_INFINITY),
        (6.0, 0.5),
        (7.0, 0.0),
    ]));
    let paths = series_paths(&root);
    // [0,1], [3] (isolated: a dot), [4] (dot), [6,7]
    assert_eq!(paths[0].len(), 2, "{:?}", paths[0]);
    let dots = root
        .find_all("circle")
        .into_iter()
        .filter(|c| c.has_class("series"))
        .count();
    assert_eq!(dots, 2);
    for bad in ["NaN", "inf"] {
        assert!(!svg.contains(bad), "{bad} in output");
    }
}

#[test]
fn points_at_or_below_zero_are_skipped_on_a_log_axis() {
    let mut chart = Chart::new("t", Axis::log10("f (Hz)"), Axis::log10("G"));
    chart.series.push(Series::new(
        "s",
        vec![
            (1.0, 1.0),
            (2.0, 2.0),
            (3.0, 0.0),
            (4.0, 4.0),
            (5.0, 5.0),
            (-1.0, 3.0),
            (0.0, 1.0),
        ],
    ));
    let (_, root) = render_ok(&chart);
    let paths = series_paths(&root);
    assert_eq!(paths[0].len(), 2, "{:?}", paths[0]);
    let rect = plot_rects(&root)[0];
    for p in paths[0].iter().flatten() {
        assert!(inside(rect, *p));
    }
}

#[test]
fn extreme_values_never_panic() {
    let mut chart = simple_chart(vec![
        (0.0, 1e308),
        (1.0, -1e308),
        (2.0, 5e-324),
        (3.0, 1.0),
        (4.0, f64::MAX),
        (5.0, 2.0),
    ]);
    let (_, root) = render_ok(&chart);
    assert_eq!(series_paths(&root).len(), 1);
    chart.y = Axis::log10("y").with_range(1e-300, 1e300);
    render_ok(&chart);
    chart.y = Axis::linear("y").with_range(-1e-3, 1e-3);
    chart.x = Axis::linear("x").with_range(1e15, 1e15 + 1e4);
    render_ok(&chart);
}

#[test]
fn empty_charts_are_errors() {
    let chart = Chart::new("Nothing here", Axis::linear("x"), Axis::linear("y"));
    let err = render_svg(&chart).unwrap_err();
    assert!(matches!(err, PlotError::Empty { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.contains("\"Nothing here\"") && msg.contains("nothing to draw"),
        "{msg}"
    );
}

#[test]
fn all_invalid_data_is_an_error() {
    let chart = simple_chart(vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)]);
    let err = render_svg(&chart).unwrap_err();
    assert!(matches!(err, PlotError::NoDrawableData { .. }), "{err:?}");
    assert!(err.to_string().contains("non-finite"), "{err}");

    let mut log = Chart::new("log", Axis::log10("f (Hz)"), Axis::linear("dB"));
    log.series
        .push(Series::new("s", vec![(0.0, 1.0), (-1.0, 2.0)]));
    let err = render_svg(&log).unwrap_err();
    assert!(err.to_string().contains("x: log10"), "{err}");

    let empty_series = simple_chart(Vec::new());
    assert!(matches!(
        render_svg(&empty_series).unwrap_err(),
        PlotError::NoDrawableData { .. }
    ));
}

#[test]
fn invalid_explicit_ranges_are_errors_naming_the_value() {
    let base = simple_chart(vec![(1.0, 1.0), (2.0, 2.0)]);
    let cases: Vec<(Axis, bool, &str)> = vec![
        (
            Axis::linear("time (s)").with_range(5.0, 5.0),
            true,
            "minimum 5 must be less than maximum 5",
        ),
        (
            Axis::linear("time (s)").with_range(5.0, 1.0),
            true,
            "minimum 5 must be less than maximum 1",
        ),
        (
            Axis::linear("time (s)").with_range(f64::NAN, 1.0),
            true,
            "minimum NaN is not finite",
        ),
        (
            Axis::linear("y (m)").with_range(0.0, f64::INFINITY),
            false,
            "maximum inf is not finite",
        ),
        (
            Axis::log10("frequency (Hz)").with_range(0.0, 15.0),
            true,
            "minimum 0 must be > 0 on a log axis",
        ),
        (
            Axis::log10("PSD").with_range(-1.0, 15.0),
            false,
            "minimum -1 must be > 0 on a log axis",
        ),
        (
            Axis::linear("y").with_range(1.0, 1.0 + 1e-15),
            false,
            "too narrow",
        ),
    ];
    for (axis, is_x, want) in cases {
        let mut chart = base.clone();
        let label = axis.label.clone();
        if is_x {
            chart.x = axis;
        } else {
            chart.y = axis;
        }
        let err = render_svg(&chart).unwrap_err();
        assert!(matches!(err, PlotError::InvalidRange { .. }), "{err:?}");
        let msg = err.to_string();
        assert!(msg.contains(want), "{msg:?} lacks {want:?}");
        assert!(
            msg.contains(&format!("{label:?}")),
            "{msg:?} lacks the label"
        );
        assert!(
            msg.starts_with(if is_x { "x axis" } else { "y axis" }),
            "{msg}"
        );
    }
}

#[test]
fn unusable_sizes_are_errors() {
    for (w, h) in [(0, 500), (100, 500), (800, 10), (30000, 500)] {
        let mut chart = bode_chart();
        chart.width_px = w;
        chart.height_px = h;
        let err = render_svg(&chart).unwrap_err();
        assert!(
            matches!(err, PlotError::InvalidSize { .. }),
            "{w}×{h}: {err:?}"
        );
        assert!(err.to_string().contains(&format!("{w} × {h}")));
    }
    // the smallest accepted size still renders
    let mut chart = bode_chart();
    chart.width_px = 200;
    chart.height_px = 150;
    chart.legend = LegendPosition::Hidden;
    render_ok(&chart);
    // many panels in a small figure do not fit
    let mut fig = Figure::new("many", Axis::linear("t (s)"));
    for _ in 0..8 {
        let mut p = Panel::new("p", Axis::linear("y"));
        p.series
            .push(Series::new("s", vec![(0.0, 0.0), (1.0, 1.0)]));
        fig.panels.push(p);
    }
    fig.height_px = 300;
    let err = render_figure_svg(&fig).unwrap_err();
    assert!(err.to_string().contains("8 panel(s)"), "{err}");
}

#[test]
fn rendering_is_deterministic() {
    let a = render_svg(&bode_chart()).unwrap();
    let b = render_svg(&bode_chart().clone()).unwrap();
    assert_eq!(a, b);
    let fig = two_panel_figure();
    assert_eq!(
        render_figure_svg(&fig).unwrap(),
        render_figure_svg(&fig).unwrap()
    );
}

fn two_panel_figure() -> Figure {
    let f = log_grid(0.5, 20.0, 120);
    let mut fig = Figure::new("Bode", Axis::log10("frequency (Hz)"));
    let mut mag = Panel::new("magnitude", Axis::linear("magnitude (dB)"));
    let mut phase = Panel::new("phase", Axis::linear("phase (deg)"));
    for (k, label) in ["passive", "LQR"].iter().enumerate() {
        let z = 0.2 + 0.4 * k as f64;
        mag.series.push(Series::new(
            *label,
            f.iter()
                .map(|&x| (x, -20.0 * (1.0 + z * x).log10()))
                .collect(),
        ));
        phase.series.push(Series::new(
            *label,
            f.iter()
                .map(|&x| (x, -(z * x).atan().to_degrees()))
                .collect(),
        ));
    }
    fig.panels = vec![mag, phase];
    fig
}

#[test]
fn figure_panels_share_the_x_axis() {
    let svg = render_figure_svg(&two_panel_figure()).unwrap();
    let root = parse_ok(&svg);
    let rects = plot_rects(&root);
    assert_eq!(rects.len(), 2);
    assert_eq!(
        (rects[0].0, rects[0].2),
        (rects[1].0, rects[1].2),
        "aligned plot areas"
    );
    assert!(
        rects[0].1 + rects[0].3 < rects[1].1,
        "stacked without overlap"
    );
    assert_eq!(
        texts_with_class(&root, "axis-label"),
        ["magnitude (dB)", "frequency (Hz)", "phase (deg)"]
    );
    assert_eq!(
        texts_with_class(&root, "panel-title"),
        ["magnitude", "phase"]
    );
    // x tick labels only once (under the bottom panel), below it
    let x_labels: Vec<&Element> = root
        .with_class("tick")
        .into_iter()
        .filter(|t| t.attr("text-anchor") == Some("middle"))
        .collect();
    assert!(!x_labels.is_empty());
    assert!(x_labels
        .iter()
        .all(|t| t.num("y") > rects[1].1 + rects[1].3));
    let mut texts: Vec<String> = x_labels.iter().map(|t| t.text()).collect();
    let n = texts.len();
    texts.dedup();
    assert_eq!(texts.len(), n, "no x label repeated");
    // the shared legend lists each controller once
    assert_eq!(texts_with_class(&root, "legend-label"), ["passive", "LQR"]);
}

#[test]
fn figure_errors_name_the_panel() {
    let mut fig = two_panel_figure();
    fig.panels[1].y.range = Some((10.0, 0.0));
    let msg = render_figure_svg(&fig).unwrap_err().to_string();
    assert!(msg.contains("of panel 2 (\"phase\")"), "{msg}");
    let mut fig = two_panel_figure();
    fig.panels[1].series.clear();
    let msg = render_figure_svg(&fig).unwrap_err().to_string();
    assert!(
        msg.starts_with("panel 2 (\"phase\") of figure \"Bode\""),
        "{msg}"
    );
    let empty = Figure::new("none", Axis::linear("x"));
    assert!(matches!(
        render_figure_svg(&empty).unwrap_err(),
        PlotError::NoPanels { .. }
    ));
}

fn legend_box(root: &Element) -> (f64, f64, f64, f64) {
    let legend = root.with_class("legend")[0];
    let r = legend.find_all("rect")[0];
    (r.num("x"), r.num("y"), r.num("width"), r.num("height"))
}

fn overlaps(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)) -> bool {
    a.0 < b.0 + b.2 && b.0 < a.0 + a.2 && a.1 < b.1 + b.3 && b.1 < a.1 + a.3
}

#[test]
fn the_legend_stays_outside_the_plot_area_and_the_page() {
    for position in [LegendPosition::Right, LegendPosition::Below] {
        let mut chart = bode_chart();
        chart.legend = position;
        let (_, root) = render_ok(&chart);
        let legend = legend_box(&root);
        let plot = plot_rects(&root)[0];
        assert!(
            !overlaps(legend, plot),
            "{position:?}: {legend:?} over {plot:?}"
        );
        assert!(legend.0 >= 0.0 && legend.0 + legend.2 <= 800.0);
        assert!(legend.1 >= 0.0 && legend.1 + legend.3 <= 500.0);
        if position == LegendPosition::Right {
            assert!(legend.0 > plot.0 + plot.2);
        } else {
            assert!(legend.1 > plot.1 + plot.3);
        }
    }
    // a wide legend moves below the plot
    let mut chart = bode_chart();
    chart.series[0].label =
        "a very long label that would eat the plot area on the right side".into();
    let (_, root) = render_ok(&chart);
    assert!(legend_box(&root).1 > plot_rects(&root)[0].1 + plot_rects(&root)[0].3);
    // hidden
    let mut chart = bode_chart();
    chart.legend = LegendPosition::Hidden;
    let (_, root) = render_ok(&chart);
    assert!(root.with_class("legend").is_empty());
}

#[test]
fn unlabelled_items_stay_out_of_the_legend() {
    let mut chart = bode_chart();
    chart.series[1].label.clear();
    chart.references.push(Reference::XLine {
        x: 5.0,
        label: String::new(),
    });
    let (_, root) = render_ok(&chart);
    assert_eq!(
        texts_with_class(&root, "legend-label"),
        ["passive", "frequency-shaped LQR"]
    );
    assert_eq!(series_paths(&root).len(), 3);
}

#[test]
fn bands_are_shaded_clipped_and_listed() {
    let n = log_grid(0.01, 10.0, 60);
    let iso = |g: f64| {
        n.iter()
            .map(|&x| (x, g * (x / 0.1).powi(-2)))
            .collect::<Vec<_>>()
    };
    let mut chart = Chart::new(
        "PSD",
        Axis::log10("n (cycles/m)").with_range(0.05, 5.0),
        Axis::log10("Gd (m³)"),
    );
    chart
        .bands
        .push(Band::new("ISO class C", iso(128e-6), iso(512e-6)));
    chart.series.push(Series::new("road", iso(256e-6)));
    let (_, root) = render_ok(&chart);
    let rect = plot_rects(&root)[0];
    let bands: Vec<&Element> = root
        .find_all("path")
        .into_iter()
        .filter(|p| p.has_class("band"))
        .collect();
    assert_eq!(bands.len(), 1);
    let pts = path_points(bands[0].attr("d").unwrap());
    assert!(pts[0].len() >= 4);
    assert!(pts[0].iter().all(|&p| inside(rect, p)));
    assert!(bands[0].attr("d").unwrap().ends_with('Z'));
    assert!(bands[0].attr("fill-opacity").is_some());
    assert_eq!(
        texts_with_class(&root, "legend-label"),
        ["road", "ISO class C"]
    );
}

#[test]
fn references_are_drawn_and_listed() {
    let mut chart = bode_chart();
    chart.references = vec![
        Reference::XSpan {
            from: 15.0,
            to: 1.0,
            label: "thesis range".into(),
        },
        Reference::YLine {
            y: 0.0,
            label: "0 dB".into(),
        },
        Reference::XLine {
            x: -3.0,
            label: "invalid on a log axis".into(),
        },
    ];
    let (_, root) = render_ok(&chart);
    let rect = plot_rects(&root)[0];
    let spans = root.with_class("span");
    assert_eq!(spans.len(), 1);
    assert!((spans[0].num("x") - rect.0).abs() < 0.011);
    assert!((spans[0].num("width") - rect.2).abs() < 0.011);
    let lines = root.with_class("reference");
    assert_eq!(lines.len(), 1, "the invalid line is skipped");
    assert_eq!(lines[0].num("y1"), lines[0].num("y2"));
    assert_eq!(
        texts_with_class(&root, "legend-label"),
        [
            "passive",
            "LQR",
            "frequency-shaped LQR",
            "thesis range",
            "0 dB",
            "invalid on a log axis"
        ]
    );
}

#[test]
fn default_styles_differ_in_colour_and_dash_pattern() {
    let mut chart = simple_chart(vec![(0.0, 0.0), (1.0, 1.0)]);
    for k in 1..4 {
        chart.series.push(Series::new(
            format!("s{k}"),
            vec![(0.0, k as f64), (1.0, 1.0 + k as f64)],
        ));
    }
    let (_, root) = render_ok(&chart);
    let paths: Vec<&Element> = root
        .find_all("path")
        .into_iter()
        .filter(|p| p.has_class("series"))
        .collect();
    assert_eq!(paths.len(), 4);
    let mut strokes: Vec<&str> = paths.iter().map(|p| p.attr("stroke").unwrap()).collect();
    let mut dashes: Vec<&str> = paths
        .iter()
        .map(|p| p.attr("stroke-dasharray").unwrap_or("none"))
        .collect();
    strokes.dedup();
    dashes.dedup();
    assert_eq!(strokes.len(), 4);
    assert_eq!(dashes.len(), 4);
    // explicit style and colour win
    chart.series[3] = chart.series[3]
        .clone()
        .with_color(Color::rgb(1, 2, 3))
        .with_style(LineStyle::Solid);
    let (_, root) = render_ok(&chart);
    let last = root
        .find_all("path")
        .into_iter()
        .rfind(|p| p.has_class("series"))
        .unwrap();
    assert_eq!(last.attr("stroke"), Some("#010203"));
    assert_eq!(last.attr("stroke-dasharray"), None);
}

#[test]
fn text_is_readable_and_needs_no_fonts() {
    let (svg, root) = render_ok(&bode_chart());
    let texts = root.find_all("text");
    assert!(texts.len() > 10);
    for e in root.descendants() {
        if let Some(fs) = e.attr("font-size") {
            let fs: f64 = fs.parse().unwrap();
            assert!(
                fs >= 11.0 || e.name == "tspan",
                "<{}> font-size {fs}",
                e.name
            );
        }
    }
    assert!(root.attr("font-family").unwrap().ends_with("sans-serif"));
    for forbidden in ["@font-face", "<image", "<style", "<script", "href"] {
        assert!(!svg.contains(forbidden), "{forbidden}");
    }
}

#[test]
fn automatic_y_range_follows_an_explicit_x_range() {
    // Outside 1..15 Hz the curve goes to ±1000 dB; inside it stays within −20..20.
    let pts: Vec<(f64, f64)> = log_grid(0.1, 100.0, 300)
        .into_iter()
        .map(|f| {
            (
                f,
                if (1.0..=15.0).contains(&f) {
                    20.0 * (f / 4.0).log10()
                } else {
                    1000.0
                },
            )
        })
        .collect();
    let mut chart = Chart::new(
        "t",
        Axis::log10("f (Hz)").with_range(1.0, 15.0),
        Axis::linear("dB"),
    );
    chart.series.push(Series::new("s", pts));
    let (_, root) = render_ok(&chart);
    let values: Vec<f64> = tick_labels(&root)
        .iter()
        .filter_map(|l| l.replace(MINUS, "-").parse::<f64>().ok())
        .collect();
    let max = values.iter().copied().fold(f64::MIN, f64::max);
    assert!(max <= 20.0, "{values:?}");
}

#[test]
fn long_titles_are_shortened_to_fit() {
    let mut chart = bode_chart();
    chart.title = "word ".repeat(100);
    let (_, root) = render_ok(&chart);
    let title = texts_with_class(&root, "title").pop().unwrap();
    assert!(title.ends_with('…') && title.len() < 300);
}

/// A legend below the plot whose labels all fit prints them whole: the widest label is
/// not cut to "…" by rounding in the column width (once "fl fr rl …" for four corners).
#[test]
fn the_widest_legend_label_below_is_not_truncated() {
    let mut chart = simple_chart(vec![(0.0, 0.0), (1.0, 1.0)]);
    chart.legend = LegendPosition::Below;
    let base = chart.series[0].clone();
    chart.series = ["fl", "fr", "rl", "rr", "wheel hop (mm)"]
        .iter()
        .map(|l| {
            let mut s = base.clone();
            s.label = (*l).into();
            s
        })
        .collect();
    let (_, root) = render_ok(&chart);
    assert_eq!(
        texts_with_class(&root, "legend-label"),
        ["fl", "fr", "rl", "rr", "wheel hop (mm)"]
    );
    // Alone, each label is the widest: none is cut.
    for label in ["rr", "wheel hop (mm)", "m"] {
        let mut one = chart.clone();
        one.series.truncate(1);
        one.series[0].label = label.into();
        let (_, root) = render_ok(&one);
        assert_eq!(texts_with_class(&root, "legend-label"), [label]);
    }
}

#[test]
fn flat_panels_are_left_out_and_the_note_is_printed() {
    let t: Vec<f64> = (0..=100).map(|i| 0.01 * i as f64).collect();
    let panel = |title: &str, f: &dyn Fn(f64) -> f64| {
        let mut p = Panel::new(title, Axis::linear("y (m)"));
        p.series
            .push(Series::new("run", t.iter().map(|&x| (x, f(x))).collect()));
        p
    };
    let mut fig = Figure::new("run", Axis::linear("time (s)"));
    fig.panels.push(panel("moving", &|x| x.sin()));
    let mut zero = panel("zero", &|_| 0.0);
    zero.references.push(Reference::YLine {
        y: 1e-3,
        label: "limit".into(),
    });
    fig.panels.push(zero);
    // Rounding noise on a constant is still flat; NaN points are not data.
    fig.panels.push(panel("constant", &|x| {
        if x > 0.5 {
            f64::NAN
        } else {
            0.3 * (1.0 + 1e-15 * x)
        }
    }));
    fig.panels.push(panel("no data", &|_| f64::NAN));
    // A step of 1e-9 is motion, however small.
    fig.panels
        .push(panel("tiny step", &|x| if x > 0.5 { 1e-9 } else { 0.0 }));
    let removed = fig.omit_flat_panels();
    let summary: Vec<(&str, bool)> = removed
        .iter()
        .map(|(p, v)| (p.title.as_str(), v.is_nan()))
        .collect();
    assert_eq!(
        summary,
        [("zero", false), ("constant", false), ("no data", true)]
    );
    assert_eq!(removed[0].1, 0.0);
    assert!((removed[1].1 - 0.3).abs() < 1e-15);
    let kept: Vec<&str> = fig.panels.iter().map(|p| p.title.as_str()).collect();
    assert_eq!(kept, ["moving", "tiny step"]);
    // A marker or a band is data: such a panel stays.
    let mut marked = panel("marked", &|_| 0.0);
    marked.markers.push(Marker::new(0.5, 0.0, "point"));
    assert_eq!(marked.flat_value(), None);

    // Every panel flat: nothing is removed.
    let mut all_flat = Figure::new("flat", Axis::linear("time (s)"));
    all_flat.panels = vec![panel("a", &|_| 1.0), panel("b", &|_| 2.0)];
    assert!(all_flat.omit_flat_panels().is_empty());
    assert_eq!(all_flat.panels.len(), 2);

    // The note is a line under the title, above the first plot area.
    fig.note = "not drawn: zero (constant 0 m)".into();
    let root = parse_ok(&render_figure_svg(&fig).unwrap());
    assert_eq!(
        texts_with_class(&root, "note"),
        ["not drawn: zero (constant 0 m)"]
    );
    let note_y = root.with_class("note")[0].num("y");
    let title_y = root.with_class("title")[0].num("y");
    let first_panel_title_y = root.with_class("panel-title")[0].num("y");
    assert!(title_y < note_y && note_y < first_panel_title_y - 10.0);
}

/// Whether segment a–b has a point in the box (x0, y0, x1, y1): sampled finely, an
/// independent check of the renderer's exact clip.
fn segment_meets_box(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> bool {
    (0..=2000).any(|k| {
        let t = k as f64 / 2000.0;
        let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
        x >= r.0 && x <= r.2 && y >= r.1 && y <= r.3
    })
}

#[test]
fn marker_labels_are_crossed_by_no_curve() {
    // Three curves through one point (as every law passes through an invariant point):
    // rising, flat and falling; and a reference line just above it.
    let x: Vec<f64> = (0..=200).map(|i| i as f64 / 20.0).collect();
    let mut chart = Chart::new("fan", Axis::linear("x (1)"), Axis::linear("y (1)"));
    for (label, slope) in [("rising", 1.0), ("flat", 0.0), ("falling", -1.0)] {
        chart.series.push(Series::new(
            label,
            x.iter().map(|&x| (x, 5.0 + slope * (x - 5.0))).collect(),
        ));
    }
    chart.references.push(Reference::YLine {
        y: 5.3,
        label: "limit".into(),
    });
    chart.y = Axis::linear("y (1)").with_range(0.0, 10.0);
    chart.x = Axis::linear("x (1)").with_range(0.0, 10.0);
    chart
        .markers
        .push(Marker::new(5.0, 5.0, "invariant point 8.188 Hz, -15.67 dB"));
    chart.markers.push(Marker::new(9.5, 9.5, "end"));
    let (_, root) = render_ok(&chart);
    let mut segments: Vec<((f64, f64), (f64, f64))> = Vec::new();
    for path in root.with_class("series") {
        for piece in path_points(path.attr("d").unwrap()) {
            segments.extend(piece.windows(2).map(|w| (w[0], w[1])));
        }
    }
    for line in root.with_class("reference") {
        segments.push((
            (line.num("x1"), line.num("y1")),
            (line.num("x2"), line.num("y2")),
        ));
    }
    assert!(segments.len() > 100);
    let rect = plot_rects(&root)[0];
    let labels = root.with_class("marker-label");
    assert_eq!(labels.len(), 2);
    let mut boxes = Vec::new();
    for label in labels {
        // A box inside the real one: from the start of the text, 0.45 em a character
        // (narrower than any sans-serif font's average), cap height above the baseline.
        let (x, y) = (label.num("x"), label.num("y"));
        assert_eq!(label.attr("text-anchor"), Some("start"));
        let w = 0.45 * 12.0 * label.text().chars().count() as f64;
        let b = (x, y - 0.7 * 12.0, x + w, y);
        for &(a, c) in &segments {
            assert!(
                !segment_meets_box(a, c, b),
                "{:?} at {b:?} crossed by {a:?}–{c:?}",
                label.text()
            );
        }
        assert!(
            b.0 >= rect.0 && b.2 <= rect.0 + rect.2,
            "inside the plot area"
        );
        assert!(
            b.1 >= rect.1 && b.3 <= rect.1 + rect.3,
            "inside the plot area"
        );
        boxes.push(b);
    }
    let (a, b) = (boxes[0], boxes[1]);
    assert!(
        a.2 < b.0 || b.2 < a.0 || a.3 < b.1 || b.3 < a.1,
        "labels apart"
    );
}
