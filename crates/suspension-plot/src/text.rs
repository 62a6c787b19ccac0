//! Text helpers: XML escaping, a glyph-width estimate and number formatting.

/// The `font-family` of every text element: common sans-serif fonts, no files needed.
pub(crate) const FONT_FAMILY: &str =
    "Arial, Helvetica, 'Liberation Sans', 'DejaVu Sans', sans-serif";

/// Escapes text for XML content and attribute values. Characters XML 1.0 forbids
/// (control characters other than tab) and line breaks become spaces.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' => out.push(' '),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Advance widths (1/1000 em) of ASCII 32..=126 in DejaVu Sans, the widest of the
/// common sans-serif fonts (Arial, Helvetica and Liberation Sans are narrower), so that
/// a layout computed with them fits whichever font the viewer picks.
const ASCII_WIDTHS: [u16; 95] = [
    318, 401, 460, 838, 636, 950, 780, 275, 390, 390, 500, 838, 318, 361, 318, 337, // ' '../
    636, 636, 636, 636, 636, 636, 636, 636, 636, 636, // 0..9
    337, 337, 838, 838, 838, 531, 1000, // :..@
    684, 686, 698, 770, 632, 575, 775, 752, 295, 295, 656, 557, 863, // A..M
    748, 787, 603, 787, 695, 635, 611, 732, 684, 989, 685, 611, 685, // N..Z
    390, 337, 390, 838, 500, 500, // [..`
    613, 635, 550, 635, 615, 352, 635, 634, 278, 278, 579, 278, 974, // a..m
    634, 612, 635, 635, 411, 521, 392, 634, 592, 818, 592, 592, 525, // n..z
    636, 337, 636, 838, // {..~
];

/// Small safety margin over the table (hinting, kerning differences).
const WIDTH_FACTOR: f64 = 1.02;

/// Estimated advance width in px of `s` at `font_size` px (regular weight).
pub(crate) fn text_width(s: &str, font_size: f64) -> f64 {
    let units: u32 = s
        .chars()
        .map(|c| {
            let code = c as u32;
            if (32..=126).contains(&code) {
                u32::from(ASCII_WIDTHS[(code - 32) as usize])
            } else if ('\u{0300}'..='\u{036f}').contains(&c) {
                0 // combining marks
            } else if ('\u{2070}'..='\u{209f}').contains(&c) || "¹²³".contains(c) {
                401 // superscripts and subscripts
            } else if "−×±≤≥".contains(c) {
                838
            } else if "°–".contains(c) {
                500
            } else if "—…".contains(c)
                || ('\u{2e80}'..='\u{9fff}').contains(&c)
                || ('\u{ac00}'..='\u{d7af}').contains(&c)
            {
                1000 // dashes, ellipsis, CJK, Hangul
            } else {
                700
            }
        })
        .sum();
    f64::from(units) / 1000.0 * font_size * WIDTH_FACTOR
}

/// `s` shortened with an ellipsis so that it fits `max_width` px.
pub(crate) fn truncate_to_width(s: &str, font_size: f64, max_width: f64) -> String {
    if text_width(s, font_size) <= max_width {
        return s.to_string();
    }
    let mut out = String::new();
    for c in s.chars() {
        let mut candidate = out.clone();
        candidate.push(c);
        candidate.push('…');
        if text_width(&candidate, font_size) > max_width {
            break;
        }
        out.push(c);
    }
    out.push('…');
    out
}

/// A coordinate with at most two decimals, without trailing zeros or `-0`.
pub(crate) fn coord(v: f64) -> String {
    let mut s = format!("{v:.2}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".to_string();
    }
    s
}

/// A tick label: `text`, optionally followed by a superscript (an exponent).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Label {
    pub text: String,
    pub sup: Option<String>,
}

/// Size of a superscript relative to the label.
pub(crate) const SUP_SCALE: f64 = 0.8;

impl Label {
    pub(crate) fn plain(text: String) -> Self {
        Self { text, sup: None }
    }

    pub(crate) fn width(&self, font_size: f64) -> f64 {
        text_width(&self.text, font_size)
            + self
                .sup
                .as_deref()
                .map_or(0.0, |s| text_width(s, font_size * SUP_SCALE))
    }
}

const MINUS: char = '\u{2212}';

fn signed(neg: bool, body: String) -> String {
    if neg {
        format!("{MINUS}{body}")
    } else {
        body
    }
}

/// The exact decimal `n · 10^e`, e.g. `(15, -1)` → `1.5`, `(3, 2)` → `300`,
/// `(-5, -2)` → `−0.05`. Negative numbers use the typographic minus sign.
pub(crate) fn scaled_decimal(n: i64, e: i32) -> String {
    let digits = n.unsigned_abs().to_string();
    let body = if n == 0 {
        if e < 0 {
            format!("0.{}", "0".repeat(e.unsigned_abs() as usize))
        } else {
            "0".to_string()
        }
    } else if e >= 0 {
        format!("{digits}{}", "0".repeat(e as usize))
    } else {
        let d = e.unsigned_abs() as usize;
        if digits.len() <= d {
            format!("0.{}{digits}", "0".repeat(d - digits.len()))
        } else {
            let (int, frac) = digits.split_at(digits.len() - d);
            format!("{int}.{frac}")
        }
    };
    signed(n < 0, body)
}

/// An exponent for a superscript, with the typographic minus sign.
pub(crate) fn exponent(e: i64) -> String {
    signed(e < 0, e.unsigned_abs().to_string())
}

/// `n · 10^e` in scientific form: `1.5×10⁻⁵` (as text `1.5×10` plus superscript `−5`),
/// `10³` for a mantissa of one, `0` for zero.
pub(crate) fn scaled_scientific(n: i64, e: i32) -> Label {
    if n == 0 {
        return Label::plain("0".to_string());
    }
    let digits = n.unsigned_abs().to_string();
    let exp = i64::from(e) + digits.len() as i64 - 1;
    let (first, rest) = digits.split_at(1);
    let rest = rest.trim_end_matches('0');
    let mantissa = if rest.is_empty() {
        first.to_string()
    } else {
        format!("{first}.{rest}")
    };
    let text = if mantissa == "1" {
        signed(n < 0, "10".to_string())
    } else {
        signed(n < 0, format!("{mantissa}×10"))
    };
    Label {
        text,
        sup: Some(exponent(exp)),
    }
}

/// FNV-1a, for deterministic element ids.
pub(crate) fn fnv1a(bytes: impl IntoIterator<Item = u8>, mut hash: u32) -> u32 {
    for b in bytes {
        hash ^= u32::from(b);
        hash = hash.wrapping_mul(0x0100_0193);
    }
    hash
}

pub(crate) const FNV_OFFSET: u32 = 0x811c_9dc5;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_specials_and_controls() {
        assert_eq!(escape("a<b & c>'d\"\n"), "a&lt;b &amp; c&gt;&apos;d&quot; ");
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(scaled_decimal(15, -1), "1.5");
        assert_eq!(scaled_decimal(3, 2), "300");
        assert_eq!(scaled_decimal(-5, -2), "\u{2212}0.05");
        assert_eq!(scaled_decimal(0, -1), "0.0");
        assert_eq!(scaled_decimal(10, -1), "1.0");
        assert_eq!(scaled_decimal(0, 1), "0");
    }

    #[test]
    fn scientific_labels() {
        assert_eq!(
            scaled_scientific(15, -6),
            Label {
                text: "1.5×10".into(),
                sup: Some("\u{2212}5".into())
            }
        );
        assert_eq!(
            scaled_scientific(1, 3),
            Label {
                text: "10".into(),
                sup: Some("3".into())
            }
        );
        assert_eq!(scaled_scientific(0, 3), Label::plain("0".into()));
    }

    #[test]
    fn coordinates_are_short() {
        assert_eq!(coord(1.0), "1");
        assert_eq!(coord(1.256), "1.26");
        assert_eq!(coord(-0.001), "0");
        assert_eq!(coord(12.5), "12.5");
    }

    #[test]
    fn truncation_adds_ellipsis() {
        let s = truncate_to_width("a very long legend label indeed", 12.0, 60.0);
        assert!(s.ends_with('…'));
        assert!(text_width(&s, 12.0) <= 60.0);
        assert_eq!(truncate_to_width("ok", 12.0, 60.0), "ok");
    }
}
