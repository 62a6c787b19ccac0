//! Aligned plain-text tables shared by the commands and the report: the generic table,
//! the force-loop mode table and the valve-sizing criteria.

use crate::output::fmt_shortest;
use crate::output::fmt_sig;
use suspension::analysis::valve_sizing::SizingCriterion as C;
use suspension::analysis::valve_sizing::ValveSizing;
use suspension::analysis::valve_sizing::LPM_PER_M3_PER_S;
use suspension::hydraulic::Mode;
use suspension::hydraulic::RestStability;

/// An aligned plain-text table: `header` lines, then `rows`; the columns listed in `left`
/// are left-aligned, the others right-aligned; columns are separated by two spaces and
/// each line is indented by `indent`.
pub fn table(header: &[Vec<String>], rows: &[Vec<String>], left: &[usize], indent: &str) -> String {
    let columns = header.iter().chain(rows).map(Vec::len).max().unwrap_or(0);
    let mut widths = vec![0usize; columns];
    for row in header.iter().chain(rows) {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut out = String::new();
    for row in header.iter().chain(rows) {
        let mut line = String::from(indent);
        for (i, w) in widths.iter().enumerate() {
            let cell = row.get(i).map_or("", String::as_str);
            let pad = " ".repeat(w - cell.chars().count());
            if i > 0 {
                line.push_str("  ");
            }
            if left.contains(&i) {
                line.push_str(cell);
                line.push_str(&pad);
            } else {
                line.push_str(&pad);
                line.push_str(cell);
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

/// A value for a human table: `digits` significant digits, `—` when missing.
pub fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| crate::output::fmt_sig(x, digits))
}

/// The column-name suffix of an SI unit: `m` → `_m`, `m/s²` → `_m_per_s2`, `N` → `_n`,
/// `m/s` → `_m_per_s`; nothing for a pure number.
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" | "1" => String::new(),
        "m/s²" => "_m_per_s2".into(),
        "m/s" => "_m_per_s".into(),
        // The vibration dose value's unit: `^` and `.` are not name characters.
        "m/s^1.75" => "_m_per_s1_75".into(),
        other => format!("_{}", other.to_ascii_lowercase().replace('/', "_per_")),
    }
}

/// λ as `re ± im i` for a pair, `re` for a real mode.
pub fn eigenvalue_text(m: &Mode) -> String {
    if m.damped_frequency_hz > 0.0 {
        format!(
            "{} ± {}i",
            fmt_sig(m.eigenvalue.re, 4),
            fmt_sig(m.eigenvalue.im, 4)
        )
    } else {
        fmt_sig(m.eigenvalue.re, 4)
    }
}

/// The columns of the mode table, and their units.
pub const MODE_COLUMNS: [&str; 6] = [
    "eigenvalue",
    "natural freq.",
    "damped freq.",
    "damping ratio",
    "growth rate",
    "",
];

/// The units of [`MODE_COLUMNS`].
pub const MODE_UNITS: [&str; 6] = ["1/s", "Hz", "Hz", "dimensionless", "1/s", ""];

/// One row per mode, least damped first, in the columns of [`MODE_COLUMNS`].
pub fn mode_rows(rest: &RestStability) -> Vec<Vec<String>> {
    rest.modes
        .iter()
        .map(|m| {
            let note = if m.neutral {
                "neutral".to_string()
            } else if let Some(t) = m.doubling_time_s() {
                format!("GROWS: doubles every {} s", fmt_sig(t, 3))
            } else {
                String::new()
            };
            vec![
                eigenvalue_text(m),
                fmt_sig(m.natural_frequency_hz, 4),
                fmt_sig(m.damped_frequency_hz, 4),
                fmt_sig(m.damping_ratio, 4),
                fmt_sig(m.growth_rate_per_s, 4),
                note,
            ]
        })
        .collect()
}

/// The three sizing criteria as table rows: criterion, requirement, factor on Csp·Kf
/// (dimensionless), status. Shared by `size-valve` and the report's section 4.
pub(crate) fn criteria_rows(s: &ValveSizing) -> Vec<Vec<String>> {
    let d = &s.diagnosis;
    let f = &s.flow_capacity;
    let status = |m: f64, criterion: C| {
        if s.governing_criterion == criterion {
            "governs"
        } else if m > 1.0 {
            "configured valve short, not governing"
        } else {
            "configured valve meets it"
        }
        .to_string()
    };
    vec![
        vec![
            "lock-up damping".to_string(),
            format!(
                "c_eq ≤ {} × c_crit = {} N·s/m (configured: {} N·s/m)",
                fmt_shortest(s.target_fraction_of_critical),
                fmt_sig(
                    s.target_fraction_of_critical * d.body_critical_damping_n_s_per_m,
                    4
                ),
                fmt_sig(d.equivalent_damping_n_s_per_m, 4)
            ),
            fmt_sig(s.damping_gain_factor, 4),
            status(s.damping_gain_factor, C::LockUpDamping),
        ],
        vec![
            "force bandwidth (load blocked)".to_string(),
            format!(
                "k_h/(2π c_eq) ≥ {} Hz (configured: {} Hz)",
                fmt_shortest(s.bandwidth_hz),
                fmt_sig(d.force_bandwidth_hz, 4)
            ),
            fmt_sig(s.bandwidth_gain_factor, 4),
            status(s.bandwidth_gain_factor, C::ForceBandwidth),
        ],
        vec![
            "flow capacity (design road)".to_string(),
            format!(
                "Q_L = {} L/min at {} Hz, |P_L| = {} MPa: Csp ≥ {} (the configured valve fully open passes {} L/min there)",
                fmt_sig(f.load_flow_m3_per_s * LPM_PER_M3_PER_S, 4),
                fmt_sig(f.frequency_hz, 4),
                fmt_sig(1e-6 * f.load_pressure_pa, 3),
                fmt_sig(f.required_flow_coefficient, 4),
                fmt_sig(f.configured_open_flow_m3_per_s * LPM_PER_M3_PER_S, 4)
            ),
            fmt_sig(s.flow_capacity_gain_factor, 4),
            status(s.flow_capacity_gain_factor, C::FlowCapacity),
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_and_unit_suffixes() {
        assert_eq!(unit_suffix("m/s²"), "_m_per_s2");
        assert_eq!(unit_suffix("N"), "_n");
        assert_eq!(unit_suffix("1"), "");
        assert_eq!(unit_suffix("m"), "_m");
        let t = table(
            &[vec!["a".into(), "bb".into()]],
            &[vec!["xyz".into(), "1".into()]],
            &[0],
            "  ",
        );
        assert_eq!(t, "  a    bb\n  xyz   1\n");
    }
}
