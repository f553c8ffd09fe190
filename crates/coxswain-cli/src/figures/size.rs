//! The printed size of figures and plots: `--figure-width`, defined once here for every
//! subcommand that draws (`compare`, `reproduce`, `sweep`, `merge`).
//!
//! A figure is drawn for a page: its SVG is `width` CSS pixels wide (96 to the inch), its PDF
//! page as many inches, and its PNG twice as many pixels (`render::PNG_SCALE`). By default
//! each figure takes the width of a column of a two-column paper (3.5 in) or of the whole text
//! (7 in), as its panels need; `--figure-width` gives every figure the same width instead. The
//! fonts keep their size (tick labels 7.5 pt: the layout has 1.5 drawing units per CSS pixel)
//! whatever the width: a narrower figure has smaller panels, not smaller text, and the layout
//! makes room (`draw.rs`: stacked panels, fewer ticks, wrapped titles).

use std::fmt;
use std::str::FromStr;

/// CSS pixels per inch: the unit of the SVG's size and of the PDF page (svg2pdf at 96 dpi).
pub const PX_PER_INCH: f64 = 96.0;

/// Millimetres per inch.
const MM_PER_INCH: f64 = 25.4;

/// The narrowest width `--figure-width` accepts (inches): below it the tick labels and the
/// legend leave no room for the panels.
pub const MIN_INCHES: f64 = 2.0;

/// The widest width `--figure-width` accepts (inches).
pub const MAX_INCHES: f64 = 20.0;

/// The width of a figure on the page.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureWidth {
    inches: f64,
}

impl FigureWidth {
    /// One column of a two-column paper: 3.5 in (88.9 mm).
    pub const SINGLE_COLUMN: Self = Self { inches: 3.5 };
    /// The text width of a two-column paper, or a figure spanning both columns: 7 in.
    pub const DOUBLE_COLUMN: Self = Self { inches: 7.0 };

    /// A width of `inches`, if it lies within [[`MIN_INCHES`], [`MAX_INCHES`]].
    pub fn from_inches(inches: f64) -> Option<Self> {
        (MIN_INCHES..=MAX_INCHES)
            .contains(&inches)
            .then_some(Self { inches })
    }

    /// The width in inches.
    pub fn inches(self) -> f64 {
        self.inches
    }

    /// The width in CSS pixels (96 to the inch), rounded to an even number so that the
    /// drawing units (1.5 per pixel) are whole.
    pub fn px(self) -> u32 {
        2 * (self.inches * PX_PER_INCH / 2.0).round() as u32
    }
}

impl fmt::Display for FigureWidth {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}in", self.inches)
    }
}

/// A `--figure-width` value that is not a length in range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FigureWidthError {
    /// Not a number followed by `in` or `mm`.
    #[error("`{0}` is not a length: write a number followed by `in` or `mm`, e.g. 3.5in or 89mm")]
    NotALength(String),
    /// Outside the accepted range.
    #[error(
        "`{0}` is outside {MIN_INCHES}–{MAX_INCHES} in ({min}–{max} mm)",
        min = MIN_INCHES * MM_PER_INCH,
        max = MAX_INCHES * MM_PER_INCH
    )]
    OutOfRange(String),
}

impl FromStr for FigureWidth {
    type Err = FigureWidthError;

    /// `3.5in`, `7 in`, `89mm`: a finite number and the unit `in` or `mm`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let text = s.trim();
        let (number, per_inch) = if let Some(n) = text.strip_suffix("in") {
            (n, 1.0)
        } else if let Some(n) = text.strip_suffix("mm") {
            (n, MM_PER_INCH)
        } else {
            return Err(FigureWidthError::NotALength(s.to_owned()));
        };
        let value: f64 = number
            .trim()
            .parse()
            .map_err(|_| FigureWidthError::NotALength(s.to_owned()))?;
        if !value.is_finite() {
            return Err(FigureWidthError::NotALength(s.to_owned()));
        }
        Self::from_inches(value / per_inch)
            .ok_or_else(|| FigureWidthError::OutOfRange(s.to_owned()))
    }
}

/// The `--figure-width` flag, for the subcommands that draw figures or plots.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct FigureArgs {
    /// Width of every figure or plot, in inches or millimetres (e.g. 3.5in, 7in, 89mm; 2 to
    /// 20 in). Default: each figure's own, 3.5 in (one column) or 7 in (two columns).
    #[arg(long, value_name = "LENGTH")]
    pub figure_width: Option<FigureWidth>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_parse_in_inches_and_millimetres() {
        assert_eq!("3.5in".parse(), Ok(FigureWidth::SINGLE_COLUMN));
        assert_eq!(" 7 in".parse(), Ok(FigureWidth::DOUBLE_COLUMN));
        // 177.8 mm is 7 in.
        let w: FigureWidth = "177.8mm".parse().unwrap();
        assert!((w.inches() - 7.0).abs() < 1e-12);
        assert_eq!(FigureWidth::SINGLE_COLUMN.px(), 336);
        assert_eq!(FigureWidth::DOUBLE_COLUMN.px(), 672);
        for bad in ["3.5", "in", "3.5cm", "NaNin", "infmm", "-3in"] {
            assert!(bad.parse::<FigureWidth>().is_err(), "{bad}");
        }
        assert_eq!(
            "1in".parse::<FigureWidth>().unwrap_err().to_string(),
            "`1in` is outside 2–20 in (50.8–508 mm)"
        );
        assert_eq!(
            "3.5".parse::<FigureWidth>().unwrap_err().to_string(),
            "`3.5` is not a length: write a number followed by `in` or `mm`, e.g. 3.5in or 89mm"
        );
    }
}
