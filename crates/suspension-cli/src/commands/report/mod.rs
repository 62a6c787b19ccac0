//! `suspension report`: the whole thesis analysis of the configured suspension in one
//! self-contained HTML page (inline SVG and CSS, no script, no font or file fetched):
//! the findings first, then the model, the designs beside the thesis's printed values,
//! the thesis's figures recomputed, the force-loop diagnosis and valve sizing, the
//! ISO 8608 / ISO 2631 comparison, the benchmark or the whole vehicle, how the page was
//! produced, and the parameter tables in an appendix.
//!
//! The summary at the top is made of the sections' own [`Finding`]s: each section that
//! computes a headline (the lock-up, the valve, the errata, the best law on the roads)
//! returns it with a link to where it is shown, from the same values as its body, so the
//! summary cannot disagree with the page. The stylesheet has a print block: A4 pages,
//! page-wide figures that never break across pages, the contents list as a table of
//! contents (the browser's "print to PDF" gives the paper report).
//!
//! Glue only, like every command: each section is computed from the library
//! (`suspension::analysis`, `suspension::lqr`, …) and the SVG charts of
//! [`crate::plots`] / `suspension-plot`. The sections are independent and run in
//! parallel; the page is written to a temporary file and renamed into place only when
//! every section succeeded, so a failed run never leaves a page that looks complete.
//!
//! The data behind every figure and table ([`data`]) is written beside the page as
//! `DIR/data/<id>.csv` and linked under it, or carried in the page as `data:` URLs
//! (`--single-file`, `--out -`). Every file is written to a temporary first; the data
//! files are renamed into place, then the page, last.

use crate::cli::ReportArgs;

mod benchmark;
mod beyond;
pub mod data;
mod figures;
mod model;
mod vehicle;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use suspension::analysis::actuator::desired_force;
use suspension::analysis::frequency::{FrequencyGrid, Spacing};
use suspension::analysis::hydraulic_runs::{
    hydraulic_frequency_response, HydraulicPoint, RunSettings,
};
use suspension::analysis::parallel::{parallel_map, with_pool};
use suspension::analysis::periodic::PeriodicOptions;
use suspension::analysis::Controller;
use suspension::lqr::DesignReport;

use crate::config::load;
use crate::config::Config;
use crate::controllers::design_report;
use crate::error::CliError;
use crate::files::AtomicFile;
use crate::flags::threads;
use crate::output::fmt_sig;
use crate::stderr::write_stderr;
use data::{is_data_file_name, table_csv, DataSink, DATA_DIR};

/// What every section is computed from.
pub struct Context<'a> {
    /// The effective configuration.
    pub config: &'a Config,
    /// Its designs.
    pub design: &'a DesignReport,
    /// Threads a section may use for its sweeps.
    pub threads: usize,
    /// The command line that made the page.
    pub command: String,
    /// The figures' and tables' CSV, collected as the sections link them.
    pub data: DataSink,
    /// The rig as configured, with the thesis's sub-optimal law, through the hydraulic
    /// actuator on [`RIG_SWEEP_POINTS`] frequencies from 1 to 15 Hz (run settings and
    /// periodic options at their defaults): run once, before the sections, for both
    /// Figure 5.8 and the force-loop section's check of the configured valve. `None`
    /// when it failed; each section then runs its own and reports its own error.
    pub rig_sweep: Option<Vec<HydraulicPoint>>,
}

/// Points of [`Context::rig_sweep`]: 0.25 Hz steps from 1 to 15 Hz.
pub const RIG_SWEEP_POINTS: usize = 57;

/// The grid of [`Context::rig_sweep`] and of the thesis figures' hydraulic sweeps.
pub fn rig_sweep_grid() -> Result<FrequencyGrid, suspension::analysis::AnalysisError> {
    FrequencyGrid::new(1.0, 15.0, RIG_SWEEP_POINTS, Spacing::Linear)
}

/// [`Context::rig_sweep`] for `config`, or `None` if it cannot be run.
fn rig_sweep(
    config: &Config,
    design: &DesignReport,
    threads: usize,
) -> Option<Vec<HydraulicPoint>> {
    let study = config.study();
    let law = desired_force(Controller::SubOptimal, study, design).ok()?;
    hydraulic_frequency_response(
        study,
        law,
        &rig_sweep_grid().ok()?.frequencies_hz(),
        &RunSettings::DEFAULT,
        &PeriodicOptions::DEFAULT,
        threads,
        |_, _| {},
    )
    .ok()
}

/// One section of the page: an `<h2>` with `id` and its body (HTML, already escaped).
pub struct Section {
    /// Anchor (also the table of contents' link).
    pub id: &'static str,
    /// Heading text (plain; escaped when written).
    pub title: String,
    /// Body HTML.
    pub body: String,
    /// Number of figures in the body.
    pub figures: usize,
    /// The section's headlines for the summary at the top of the page, in order.
    pub findings: Vec<Finding>,
}

impl Section {
    /// Whether the section is an appendix (after the numbered sections).
    pub fn appendix(&self) -> bool {
        self.title.starts_with("Appendix")
    }
}

/// One line of the page's summary: a sentence with its numbers, computed from the values
/// its section shows, and a link to where they are shown.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// A short bold lead, e.g. `Lock-up.` (plain text).
    pub lead: String,
    /// The sentence (plain text; escaped when written).
    pub text: String,
    /// The anchor it links to, without `#` (a section, a heading, a figure or an erratum).
    pub link: String,
    /// The link's text, e.g. `section 4.1` (plain text).
    pub label: String,
}

impl Finding {
    /// A finding linking to `#link`, labelled `label`.
    pub fn new(lead: &str, text: String, link: &str, label: &str) -> Self {
        Finding {
            lead: lead.to_string(),
            text,
            link: link.to_string(),
            label: label.to_string(),
        }
    }
}

/// A `note` box saying what could not be computed and why (message and hint escaped).
pub fn not_computed(what: &str, e: &CliError) -> String {
    let mut text = format!("{what} could not be computed: {}", e.message);
    if let Some(hint) = &e.hint {
        text.push_str(&format!(" ({hint})"));
    }
    format!("<p class=\"note\">{}</p>\n", escape(&text))
}

/// A sub-heading.
pub fn heading(text: &str) -> String {
    format!("<h3>{}</h3>\n", escape(text))
}

/// A sub-heading with an anchor `id` (a summary line links to it).
pub fn heading_with_id(id: &str, text: &str) -> String {
    format!("<h3 id=\"{}\">{}</h3>\n", escape(id), escape(text))
}

/// Escape text for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A table: header cells and rows of cells (plain text, escaped here); the first
/// `left` columns are left-aligned, the others right-aligned (numbers). `id` (`tab-…`,
/// unique on the page) names the table and its CSV, linked under it.
pub fn table_html(
    data: &DataSink,
    id: &str,
    header: &[&str],
    rows: &[Vec<String>],
    left: usize,
) -> String {
    let columns: Vec<usize> = (0..left).collect();
    aligned_table(data, id, header, rows, &columns)
}

/// A table like [`table_html`], with the columns listed in `left` (words) left-aligned
/// and the others (numbers) right-aligned. Its CSV holds the same header and cells.
pub fn aligned_table(
    data: &DataSink,
    id: &str,
    header: &[&str],
    rows: &[Vec<String>],
    left: &[usize],
) -> String {
    let class = |i: usize| if left.contains(&i) { "l" } else { "r" };
    let mut out = format!("<table id=\"{}\">\n<thead><tr>", escape(id));
    for (i, h) in header.iter().enumerate() {
        out.push_str(&format!("<th class=\"{}\">{}</th>", class(i), escape(h)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in rows {
        out.push_str("<tr>");
        for (i, cell) in row.iter().enumerate() {
            out.push_str(&format!("<td class=\"{}\">{}</td>", class(i), escape(cell)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
    out.push_str(&format!(
        "<p class=\"data-link\">{}</p>\n",
        data.link(id, table_csv(header, rows))
    ));
    out
}

/// A figure: the SVG inline (its XML declaration removed), a short numbered caption (what
/// to see, two or three sentences) with the link to the figure's CSV, and the details in
/// a `notes` paragraph below (none when `notes` is empty). The CSV is the plot's own
/// (`Plot::csv`, from the chart object its SVG was drawn from). `id` must be unique on
/// the page (e.g. `fig-5-1`); the browser test finds every `<figure>` and checks that its
/// SVG is not empty, the data test that its CSV has the SVG's points.
///
/// # Errors
/// An internal error for a plot without its data (an SVG drawn elsewhere).
pub fn figure_html(
    data: &DataSink,
    id: &str,
    caption: &str,
    notes: &str,
    plot: &crate::plots::Plot,
) -> Result<String, CliError> {
    if plot.csv.is_empty() {
        return Err(CliError::internal(format!(
            "report figure {id} has no data to link"
        )));
    }
    let svg = plot
        .svg
        .trim_start()
        .strip_prefix("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
        .unwrap_or(&plot.svg)
        .trim();
    let mut out = format!(
        "<figure id=\"{}\">\n{svg}\n<figcaption>{} {}</figcaption>\n</figure>\n",
        escape(id),
        escape(caption),
        data.link(id, plot.csv.clone())
    );
    if !notes.is_empty() {
        out.push_str(&format!("<p class=\"notes\">{}</p>\n", escape(notes)));
    }
    Ok(out)
}

/// A paragraph of plain text.
pub fn paragraph(text: &str) -> String {
    format!("<p>{}</p>\n", escape(text))
}

const CSS: &str = "\
body{font-family:Arial,Helvetica,'Liberation Sans','DejaVu Sans',sans-serif;margin:0 auto;max-width:1000px;padding:1em 2em 4em;color:#222;line-height:1.45}
h1{font-size:1.7em;margin-bottom:.2em}h2{margin-top:2em;border-bottom:2px solid #ddd;padding-bottom:.2em}h3{margin-top:1.5em}
table{border-collapse:collapse;margin:.8em 0;font-size:.88em}th,td{border:1px solid #ccc;padding:.25em .5em;vertical-align:top}
th{background:#f2f2f2}td.r,th.r{text-align:right;font-variant-numeric:tabular-nums}td.l,th.l{text-align:left}
figure{margin:1.5em 0;padding:0}figure svg{max-width:100%;height:auto;display:block;border:1px solid #eee}
figcaption{font-size:.9em;color:#444;margin-top:.4em}.note{background:#fff8e1;border-left:4px solid #f0c040;padding:.5em 1em;margin:1em 0}
.ok{color:#1b7a1b;font-weight:bold}.bad{color:#b00020;font-weight:bold}pre{background:#f6f6f6;padding:.8em;overflow-x:auto;font-size:.85em}
nav ol{columns:2;list-style:none;padding-left:1em;margin:.4em 0}nav p{margin:.6em 0 0}code{background:#f2f2f2;padding:0 .2em}
#summary{background:#eef4fb;border-left:4px solid #3a6ea5;padding:.1em 1.2em .5em;margin:1em 0}#summary h2{margin-top:.5em;border:0;font-size:1.25em}
#summary ul{margin:.3em 0;padding-left:1.1em;font-size:.94em}#summary ul ul{font-size:1em;margin:0}#summary li{margin:.15em 0}
@page{size:A4;margin:15mm 14mm 16mm}
@media print{body{max-width:none;margin:0;padding:0;font-size:9.5pt;line-height:1.3;color:#000}
h1{font-size:17pt;margin-top:0}h2{font-size:14pt;margin-top:0;border-bottom:1px solid #888}h2,h3{break-after:avoid;page-break-after:avoid}h3{font-size:11pt}
body>section{break-before:page;page-break-before:always}body>section#summary{break-before:auto;page-break-before:auto}
#summary{background:none;border:1px solid #888;padding:.1em 1em .4em}#summary h2{border:0}
nav{break-after:page;page-break-after:always}nav ol{columns:1}nav li{margin:.15em 0}
figure{break-inside:avoid;page-break-inside:avoid;margin:1em 0}figure svg{width:100%;max-width:100%;height:auto;max-height:215mm;border:0}
table{break-inside:avoid;page-break-inside:avoid;font-size:8.5pt}tr,th,td{break-inside:avoid;page-break-inside:avoid}thead{display:table-header-group}
#designs table,#parameters table,#provenance table{break-inside:auto;page-break-inside:auto}#parameters table{width:100%}
th{background:none;border-bottom:1.5px solid #555}code{background:none;padding:0}pre{background:none;border:1px solid #bbb;white-space:pre-wrap;overflow:visible;font-size:8pt}
.note{background:none;border-left:2pt solid #888}a{color:inherit;text-decoration:none}p,li{orphans:3;widows:3}}";

/// The rules of the figures' notes and the data links (kept apart from [`CSS`]).
const DATA_CSS: &str = "\
p.notes{font-size:.85em;color:#555;margin:-.8em 0 1.5em}
a.data{font-size:.9em;white-space:nowrap}p.data-link{font-size:.8em;margin:-.5em 0 1em}
@media print{a.data,p.data-link{display:none}}";

/// The whole page.
fn page(config: &Config, sections: &[Section], elapsed_s: f64) -> String {
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str(
        "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; img-src data:\">\n",
    );
    out.push_str(&format!(
        "<title>{}</title>\n<style>{CSS}\n{DATA_CSS}</style>\n</head>\n<body>\n",
        escape("Active suspension with hydraulic control: the thesis analysis, reproduced and corrected")
    ));
    out.push_str(
        "<h1>Active suspension with hydraulic control: the thesis analysis, reproduced and corrected</h1>\n",
    );
    out.push_str(&paragraph(&format!(
        "Computed by suspension {} for the configuration {} in {} s. Every quantity is in SI units unless a unit says otherwise.",
        env!("CARGO_PKG_VERSION"),
        config.describe_sources(),
        fmt_sig(elapsed_s, 3)
    )));
    out.push_str(&summary_html(sections));
    out.push_str("<nav>\n<p><strong>Contents</strong></p>\n<ol>\n");
    for s in sections {
        out.push_str(&format!(
            "<li><a href=\"#{}\">{}</a></li>\n",
            s.id,
            escape(&s.title)
        ));
    }
    out.push_str("</ol></nav>\n");
    for s in sections {
        out.push_str(&format!(
            "<section id=\"{}\">\n<h2>{}</h2>\n{}</section>\n",
            s.id,
            escape(&s.title),
            s.body
        ));
    }
    out.push_str("</body>\n</html>\n");
    out
}

/// The sections whose findings make the summary, in the summary's order: what locked
/// the rig up and the valve it needs, the errata, then the laws on the roads.
const SUMMARY_ORDER: [&str; 5] = [
    "force-loop",
    "designs",
    "comparison",
    "benchmark",
    "vehicle",
];

/// The summary: every section's findings, in [`SUMMARY_ORDER`], each with its link;
/// consecutive findings of one section with the same lead (the errata) share one item,
/// each line led by its label as the link.
fn summary_html(sections: &[Section]) -> String {
    let link = |f: &Finding| {
        format!(
            "{} <a href=\"#{}\">({})</a>",
            escape(&f.text),
            escape(&f.link),
            escape(&f.label)
        )
    };
    let mut items = String::new();
    for id in SUMMARY_ORDER {
        for s in sections.iter().filter(|s| s.id == id) {
            for group in s.findings.chunk_by(|a, b| a.lead == b.lead) {
                let lead = escape(&group[0].lead);
                if let [one] = group {
                    items.push_str(&format!("<li><strong>{lead}</strong> {}</li>\n", link(one)));
                } else {
                    // In a group each line's label is its link, ahead of the text.
                    items.push_str(&format!("<li><strong>{lead}</strong>\n<ul>\n"));
                    for f in group {
                        items.push_str(&format!(
                            "<li><a href=\"#{}\">{}</a>: {}</li>\n",
                            escape(&f.link),
                            escape(&f.label),
                            escape(&f.text)
                        ));
                    }
                    items.push_str("</ul></li>\n");
                }
            }
        }
    }
    let mut out = String::from(
        "<section id=\"summary\">\n<h2>Summary: what the thesis claimed, what the toolkit finds</h2>\n",
    );
    if items.is_empty() {
        out.push_str(&paragraph(
            "No section computed a finding for this configuration; the sections below say why.",
        ));
    } else {
        out.push_str(&format!("<ul>\n{items}</ul>\n"));
    }
    out.push_str("</section>\n");
    out
}

type SectionFn = fn(&Context<'_>) -> Result<Section, CliError>;

/// The sections in page order, for every vehicle.
const SECTIONS: [(&str, SectionFn); 7] = [
    ("model", model::model_section),
    ("controller designs", model::design_section),
    ("the thesis's figures", figures::figures_section),
    ("force loop and valve sizing", beyond::force_loop_section),
    (
        "ISO 8608 roads and ISO 2631 comfort",
        beyond::comparison_section,
    ),
    ("provenance", model::provenance_section),
    ("parameters", model::parameters_section),
];

/// The whole-vehicle section, before the provenance on a half or full car.
const VEHICLE_SECTION: (&str, SectionFn) = ("the whole vehicle", vehicle::vehicle_section);

/// The controller benchmark, before the provenance on the quarter car.
const BENCHMARK_SECTION: (&str, SectionFn) =
    ("the controller benchmark", benchmark::benchmark_section);

/// The sections of the page for `config`: [`SECTIONS`], with section 6 before the
/// provenance (section 7) and the appendix: the whole vehicle on a half or full car, the
/// controller benchmark on the quarter car (the benchmark runs the quarter car only).
fn sections_for(config: &Config) -> Vec<(&'static str, SectionFn)> {
    let mut v = SECTIONS.to_vec();
    let sixth = if vehicle::applies(config) {
        VEHICLE_SECTION
    } else {
        BENCHMARK_SECTION
    };
    v.insert(v.len() - 2, sixth);
    v
}

/// Write the data files to `dir/data/` and `text` to `dir/index.html`, each through a
/// temporary file in its directory: every temporary is written whole first, then the data
/// files are renamed into place and the page last, so a failure while writing leaves the
/// directory as it was, and the page never links a file that is not there. Then, when
/// the page links files (not `--single-file`), the `fig-*.csv` and `tab-*.csv` files of
/// an earlier run that it does not link are removed (nothing else is touched); a file
/// that cannot be removed is a warning. Without files, `data/` is neither made nor read.
fn write_page(dir: &Path, text: &str, files: &[(String, String)]) -> Result<PathBuf, CliError> {
    use std::io::Write;
    let fail = |what: &str, path: &Path, e: std::io::Error| {
        let hint = match e.kind() {
            std::io::ErrorKind::StorageFull
            | std::io::ErrorKind::FileTooLarge
            | std::io::ErrorKind::QuotaExceeded => crate::files::write_hint(&e),
            _ => "give --out a directory you can write to",
        };
        CliError::input(format!("cannot {what} '{}': {e}", path.display())).with_hint(hint)
    };
    std::fs::create_dir_all(dir).map_err(|e| fail("create the directory", dir, e))?;
    let data_dir = dir.join(DATA_DIR);
    if !files.is_empty() {
        std::fs::create_dir_all(&data_dir)
            .map_err(|e| fail("create the directory", &data_dir, e))?;
    }
    let mut pending = Vec::with_capacity(files.len() + 1);
    for (id, csv) in files {
        let path = data_dir.join(format!("{id}.csv"));
        let mut file = AtomicFile::create(&path).map_err(|e| fail("write", &path, e))?;
        file.writer()
            .write_all(csv.as_bytes())
            .map_err(|e| fail("write", &path, e))?;
        pending.push((path, file));
    }
    let target = dir.join("index.html");
    let mut page = AtomicFile::create(&target).map_err(|e| fail("write", &target, e))?;
    page.writer()
        .write_all(text.as_bytes())
        .map_err(|e| fail("write", &target, e))?;
    // Every file written and synced before any is renamed, then the data files renamed
    // into place, and the page last. Both steps overlap on a few threads: one after
    // another, fifty-odd syncs and renames over an earlier run's files took 0.4 s on
    // ext4 (each a journal commit), against 10 ms for the page alone; so, 30–140 ms.
    on_threads(pending.iter_mut().collect(), |(path, file)| {
        file.sync().map_err(|e| (path.clone(), e))
    })
    .map_err(|(path, e)| fail("write", &path, e))?;
    page.sync().map_err(|e| fail("write", &target, e))?;
    on_threads(pending, |(path, file)| file.commit().map_err(|e| (path, e)))
        .map_err(|(path, e)| fail("write", &path, e))?;
    page.commit().map_err(|e| fail("write", &target, e))?;
    if !files.is_empty() {
        remove_stale(&data_dir, files);
    }
    Ok(target)
}

/// Threads that sync the data files, and then rename them into place.
const SYNC_THREADS: usize = 8;

/// Run `f` on every item, the items split over at most [`SYNC_THREADS`] threads; the
/// first error of any thread (a panic is an error too).
fn on_threads<T: Send>(
    items: Vec<T>,
    f: impl Fn(T) -> Result<(), (PathBuf, std::io::Error)> + Sync,
) -> Result<(), (PathBuf, std::io::Error)> {
    let chunk = items.len().div_ceil(SYNC_THREADS).max(1);
    let mut chunks: Vec<Vec<T>> = Vec::new();
    let mut rest = items.into_iter().peekable();
    while rest.peek().is_some() {
        chunks.push(rest.by_ref().take(chunk).collect());
    }
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|items| scope.spawn(move || items.into_iter().try_for_each(f)))
            .collect();
        handles.into_iter().try_for_each(|h| {
            h.join().unwrap_or_else(|_| {
                Err((
                    PathBuf::from(DATA_DIR),
                    std::io::Error::other("a thread writing the data files panicked"),
                ))
            })
        })
    })
}

/// Remove the report's own files in `data_dir` (`fig-*.csv`, `tab-*.csv`) that are not
/// among `files`; warn about one that cannot be removed.
fn remove_stale(data_dir: &Path, files: &[(String, String)]) {
    let Ok(entries) = std::fs::read_dir(data_dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let linked = files
            .iter()
            .any(|(id, _)| name.strip_suffix(".csv") == Some(id));
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && !linked && is_data_file_name(name) {
            if let Err(e) = std::fs::remove_file(entry.path()) {
                write_stderr(&format!(
                    "warning: cannot remove the earlier run's '{}': {e}\n",
                    entry.path().display()
                ));
            }
        }
    }
}

/// Check `--out` before any work: it is a directory or can be made one (its nearest
/// existing ancestor is a directory), and its `index.html` is not a directory.
fn check_out_dir(dir: &Path) -> Result<(), CliError> {
    if dir.as_os_str() == "-" {
        return Ok(());
    }
    let refuse = |problem: String| {
        Err(CliError::input(format!(
            "cannot write the report to '{}': {problem}",
            dir.display()
        ))
        .with_hint("give --out a directory you can write to; nothing was written"))
    };
    if dir.exists() {
        if !dir.is_dir() {
            return refuse("it is a file, not a directory".to_string());
        }
        if dir.join("index.html").is_dir() {
            return refuse("its index.html is a directory".to_string());
        }
        return Ok(());
    }
    let mut ancestor = dir.parent();
    while let Some(a) = ancestor.filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() {
            if !a.is_dir() {
                return refuse(format!("'{}' is a file, not a directory", a.display()));
            }
            break;
        }
        ancestor = a.parent();
    }
    Ok(())
}

/// What one run of the report wrote, for the printed line and the Python package.
pub struct Written {
    /// The page (`DIR/index.html`), or `None` for `--out -`.
    pub page: Option<PathBuf>,
    /// The page's HTML when it went to standard output (`--out -`), else `None`.
    pub html: Option<String>,
    /// The data files written beside the page (`DIR/data/<id>.csv`), in id order; none
    /// with `--single-file` or `--out -` (their CSV is in the page).
    pub data_files: Vec<PathBuf>,
    /// The numbered sections (the appendix not counted).
    pub sections: usize,
    /// The appendices.
    pub appendices: usize,
    /// The figures of the page.
    pub figures: usize,
    /// The page's size (bytes).
    pub page_bytes: usize,
    /// The data files' total size (bytes).
    pub data_bytes: usize,
    /// Every section's findings (the summary's lines), each with its section's id, in
    /// the summary's order.
    pub findings: Vec<(&'static str, Finding)>,
    /// The wall-clock time of the whole run (s).
    pub elapsed_s: f64,
}

/// Run `suspension report` and return the text to print.
pub fn run(args: &ReportArgs) -> Result<String, CliError> {
    let started = Instant::now();
    check_out_dir(&args.out)?;
    let config = load(&args.config)?;
    let command = std::iter::once("suspension".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ");
    let w = write_report(
        &config,
        &args.out,
        threads(args.threads),
        args.single_file,
        command,
        started,
        std::io::stderr().is_terminal(),
    )?;
    if let Some(html) = w.html {
        return Ok(html);
    }
    let path = w.page.unwrap_or_else(|| args.out.join("index.html"));
    Ok(format!(
        "Wrote {} ({} sections, {} appendix, {} figures, {} kB){} in {} s.\n",
        path.display(),
        w.sections,
        w.appendices,
        w.figures,
        w.page_bytes / 1024,
        if w.data_files.is_empty() {
            String::new()
        } else {
            format!(
                " and {} data files in {} ({} kB)",
                w.data_files.len(),
                args.out.join(DATA_DIR).display(),
                w.data_bytes / 1024
            )
        },
        fmt_sig(started.elapsed().as_secs_f64(), 3)
    ))
}

/// The report of a validated `config` written to `out` (a directory, or `-` for the page
/// as [`Written::html`]) on `threads` threads: what [`run`] does after reading the
/// command line, for the Python package. `command` is the line the provenance section
/// shows; `started` the instant the run began (the page states its time); `progress`:
/// the count of finished sections on standard error (the CLI's, on a terminal).
///
/// # Errors
/// A directory that cannot be written (the path and the system's reason), a design the
/// study refuses, or a section that failed.
pub fn write_report(
    config: &Config,
    out: &Path,
    threads: usize,
    single_file: bool,
    command: String,
    started: Instant,
    progress: bool,
) -> Result<Written, CliError> {
    check_out_dir(out)?;
    let design = design_report(config)?;
    let mut context = Context {
        config,
        design: &design,
        threads,
        command,
        data: DataSink::new(single_file || out.as_os_str() == "-"),
        rig_sweep: None,
    };
    let terminal = progress;
    let sections_to_run = sections_for(config);
    let total = sections_to_run.len();
    // The count of finished sections, under a lock with the progress line so the line
    // counts up in order whichever section finishes first.
    let done = std::sync::Mutex::new(0usize);
    // One pool of `--threads` threads for the whole page: the sections run on it and so does every sweep inside them, so at most that
    // many threads compute at once (the sections once ran on six threads of their own,
    // each sweeping on all the cores).
    let results: Vec<Result<Section, CliError>> = with_pool(context.threads, || {
        context.rig_sweep = rig_sweep(config, &design, context.threads);
        let context = &context;
        parallel_map(
            &sections_to_run,
            context.threads,
            |_, (name, f)| {
                // A section that panics is reported as an internal error instead of
                // taking the page down with it.
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(context)))
                    .unwrap_or_else(|_| Err(CliError::internal("a report section panicked")));
                if let Ok(mut k) = done.lock() {
                    *k += 1;
                    if terminal {
                        write_stderr(&format!(
                            "\r\x1b[2Kreport: {k}/{total} sections ({name} done)"
                        ));
                    }
                }
                r
            },
            |_, _| {},
        )
    });
    if terminal {
        write_stderr("\n");
    }
    let mut sections = Vec::with_capacity(total);
    for r in results {
        sections.push(r?);
    }
    let figures: usize = sections.iter().map(|s| s.figures).sum();
    let appendices = sections.iter().filter(|s| s.appendix()).count();
    let elapsed = started.elapsed().as_secs_f64();
    let html = page(config, &sections, elapsed);
    let files = context.data.into_files()?;
    let mut findings = Vec::new();
    for id in SUMMARY_ORDER {
        for s in sections.iter().filter(|s| s.id == id) {
            findings.extend(s.findings.iter().map(|f| (s.id, f.clone())));
        }
    }
    let mut written = Written {
        page: None,
        html: None,
        data_files: Vec::new(),
        sections: sections.len() - appendices,
        appendices,
        figures,
        page_bytes: html.len(),
        data_bytes: 0,
        findings,
        elapsed_s: 0.0,
    };
    if out.as_os_str() == "-" {
        // The page is self-contained (its data as data: links): `--out -` writes it to
        // standard output.
        written.html = Some(html);
        written.elapsed_s = started.elapsed().as_secs_f64();
        return Ok(written);
    }
    let linked = if single_file { &[][..] } else { &files[..] };
    written.page = Some(write_page(out, &html, linked)?);
    written.data_bytes = linked.iter().map(|(_, csv)| csv.len()).sum();
    written.data_files = linked
        .iter()
        .map(|(id, _)| out.join(DATA_DIR).join(format!("{id}.csv")))
        .collect();
    written.elapsed_s = started.elapsed().as_secs_f64();
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(id: &'static str, findings: Vec<Finding>) -> Section {
        Section {
            id,
            title: id.to_string(),
            body: String::new(),
            figures: 0,
            findings,
        }
    }

    /// The summary follows SUMMARY_ORDER whatever the page order, escapes every text,
    /// groups a section's lines with one lead under it (each led by its link), and says
    /// so when no section has a finding.
    #[test]
    fn the_summary_orders_groups_and_escapes() {
        let sections = vec![
            section(
                "designs",
                vec![
                    Finding::new("Errata.", "a < b".into(), "erratum-a", "eq 1"),
                    Finding::new("Errata.", "c & d".into(), "erratum-b", "eq 2"),
                ],
            ),
            section("model", Vec::new()),
            section(
                "force-loop",
                vec![Finding::new(
                    "Lock-up.",
                    "the rig's \"loop\"".into(),
                    "force-loop-diagnosis",
                    "section 4.1",
                )],
            ),
        ];
        let html = summary_html(&sections);
        let lock = html.find("Lock-up.").unwrap();
        let errata = html.find("Errata.").unwrap();
        assert!(lock < errata, "section 4's line first: {html}");
        assert_eq!(html.matches("Errata.").count(), 1, "one lead for the group");
        assert!(html.contains("<li><a href=\"#erratum-a\">eq 1</a>: a &lt; b</li>"));
        assert!(html.contains("<li><a href=\"#erratum-b\">eq 2</a>: c &amp; d</li>"));
        assert!(html.contains(
            "the rig&#39;s &quot;loop&quot; <a href=\"#force-loop-diagnosis\">(section 4.1)</a>"
        ));
        let none = summary_html(&[section("model", Vec::new())]);
        assert!(none.contains("No section computed a finding"));
        assert!(!none.contains("<ul>"));
    }
}
