//! Tick labels that are always distinct and readable.
//!
//! One [`TickFormat`] is chosen per axis from the tick values that will be
//! drawn: a common power-of-ten factor (shown once in the axis label, e.g.
//! `×10⁻³`), an optional offset for narrow ranges far from zero (also shown
//! in the axis label), and the fewest decimals that keep every label
//! distinct. Cost: O(n log n) in the number of ticks (about ten).

/// How the tick labels of one axis are written.
#[derive(Debug, Clone, PartialEq)]
pub struct TickFormat {
    /// Labels show `(v − offset) / 10^exponent` (linear axes).
    pub exponent: i32,
    /// Subtracted before scaling; 0 unless the range is narrow compared with
    /// its distance from zero.
    pub offset: f64,
    /// Decimals after the point (linear) or of the mantissa (logarithmic).
    pub decimals: usize,
    /// Logarithmic axis: every label in scientific notation, no common factor.
    pub log: bool,
}

/// Largest number of decimals tried before giving up on distinct labels.
const MAX_DECIMALS: usize = 15;

impl TickFormat {
    /// The format for a linear axis whose ticks are `ticks` (any order).
    pub fn linear(ticks: &[f64]) -> Self {
        let mut t: Vec<f64> = ticks.iter().copied().filter(|v| v.is_finite()).collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        let (lo, hi) = match (t.first(), t.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => return Self::plain(),
        };
        let step = t
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let span = hi - lo;
        let mag = lo.abs().max(hi.abs());
        // A narrow range far from zero (more than four shared leading digits)
        // is shown relative to a round offset near its middle.
        let offset = if span > 0.0 && mag > 1e4 * span {
            let unit = 10f64.powi(span.log10().ceil() as i32 + 1);
            ((lo + hi) / 2.0 / unit).round() * unit
        } else {
            0.0
        };
        let rel_mag = (lo - offset).abs().max((hi - offset).abs());
        let exponent = if rel_mag > 0.0 && !(1e-2..1e4).contains(&rel_mag) {
            // engineering steps of three, so the factor reads like an SI prefix
            (rel_mag.log10().floor() as i32).div_euclid(3) * 3
        } else {
            0
        };
        let scaled_step = if step.is_finite() && step > 0.0 {
            step / 10f64.powi(exponent)
        } else {
            1.0
        };
        let mut f = TickFormat {
            exponent,
            offset,
            decimals: 0,
            log: false,
        };
        f.widen_until_faithful(&t, scaled_step);
        f
    }

    /// The format for a logarithmic axis whose ticks are `ticks`.
    pub fn logarithmic(ticks: &[f64]) -> Self {
        let mut t: Vec<f64> = ticks
            .iter()
            .copied()
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        let mut f = TickFormat {
            exponent: 0,
            offset: 0.0,
            decimals: 0,
            log: true,
        };
        f.widen_until_faithful(&t, 0.0);
        f
    }

    fn plain() -> Self {
        TickFormat {
            exponent: 0,
            offset: 0.0,
            decimals: 0,
            log: false,
        }
    }

    /// Add decimals until every label reads back as its tick value (to a
    /// millionth of the tick step, or of the value on a log axis) and no two
    /// labels are equal.
    fn widen_until_faithful(&mut self, sorted_ticks: &[f64], scaled_step: f64) {
        while self.decimals < MAX_DECIMALS
            && !(self.faithful(sorted_ticks, scaled_step) && self.distinct(sorted_ticks))
        {
            self.decimals += 1;
        }
    }

    fn faithful(&self, sorted_ticks: &[f64], scaled_step: f64) -> bool {
        sorted_ticks.iter().all(|&v| {
            let shown = self.label(v).parse::<f64>().unwrap_or(f64::NAN);
            if self.log {
                (shown - v).abs() <= 1e-6 * v
            } else {
                let x = (v - self.offset) / 10f64.powi(self.exponent);
                (shown - x).abs() <= 1e-6 * scaled_step
            }
        })
    }

    fn distinct(&self, sorted_ticks: &[f64]) -> bool {
        let labels: Vec<String> = sorted_ticks.iter().map(|&v| self.label(v)).collect();
        labels.windows(2).all(|w| w[0] != w[1])
    }

    /// The label of tick value `v`.
    pub fn label(&self, v: f64) -> String {
        if self.log {
            return format_sci(v, self.decimals);
        }
        let x = (v - self.offset) / 10f64.powi(self.exponent);
        let s = format!("{x:.*}", self.decimals);
        // "-0.00" reads as a different number from "0.00"
        if s.trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }

    /// What the axis label must add so the ticks read correctly: the common
    /// factor (`×10⁻³`) and the offset (`+ 1.25`), or `None`.
    pub fn axis_note(&self) -> Option<String> {
        let mut parts = Vec::new();
        if self.exponent != 0 {
            parts.push(format!("×10{}", superscript(self.exponent)));
        }
        if self.offset != 0.0 {
            parts.push(format!("offset {}", format_sci(self.offset, 6)));
        }
        (!parts.is_empty()).then(|| parts.join(", "))
    }
}

/// Shortest scientific notation with `decimals` mantissa decimals and no
/// trailing zeros beyond what distinguishes labels (`2e-7`, `2.5e-7`).
fn format_sci(v: f64, decimals: usize) -> String {
    let s = format!("{v:.*e}", decimals);
    match s.split_once('e') {
        Some((m, e)) => {
            let m = if m.contains('.') {
                m.trim_end_matches('0').trim_end_matches('.')
            } else {
                m
            };
            format!("{m}e{e}")
        }
        None => s,
    }
}

/// `-3` as `⁻³`.
fn superscript(n: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(DIGITS[c as usize - '0' as usize]);
    }
    s
}

/// The whole-decade range `[10^⌊log₁₀ lo⌋, 10^⌈log₁₀ hi⌉]` of a log axis
/// showing `lo..hi` (both > 0), at least one decade. A log axis inside one
/// decade would carry no labelled tick (plotters labels the powers of ten);
/// a range of exactly one decade ends a part in 10⁹ below its upper power
/// of ten, because plotters' light ticks `10^k (1 + i)` for i = 1…9 would
/// otherwise put the ninth on top of the next bold tick `10^(k+1)` and
/// draw its label twice.
pub(crate) fn decade_range(lo: f64, hi: f64) -> (f64, f64) {
    let a = lo.log10().floor();
    let b = hi.log10().ceil().max(a + 1.0);
    let top = 10f64.powf(b);
    if b - a <= 1.0 {
        (10f64.powf(a), top * (1.0 - 1e-9))
    } else {
        (10f64.powf(a), top)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn labels(f: &TickFormat, t: &[f64]) -> Vec<String> {
        t.iter().map(|&v| f.label(v)).collect()
    }

    #[test]
    fn gear4_case_that_used_to_repeat_labels() {
        // the main job's y axis: ticks 0.0118 … 0.0134 in steps of 2e-4 used to
        // print 0.012 and 0.013 twice with three fixed decimals
        let t: Vec<f64> = (0..9).map(|i| 0.0118 + 2e-4 * i as f64).collect();
        let f = TickFormat::linear(&t);
        let l = labels(&f, &t);
        assert_eq!(f.exponent, 0);
        assert_eq!(l[0], "0.0118");
        assert_eq!(l[8], "0.0134");
        assert_eq!(f.axis_note(), None);
        // the same ticks a thousand times smaller get a common factor
        let t: Vec<f64> = t.iter().map(|v| v * 1e-3).collect();
        let f = TickFormat::linear(&t);
        assert_eq!(f.exponent, -6);
        assert_eq!(f.label(t[0]), "11.8");
        assert_eq!(f.axis_note().as_deref(), Some("×10⁻⁶"));
    }

    #[test]
    fn moderate_values_are_plain() {
        let t = [0.0, 2.5, 5.0, 7.5, 10.0];
        let f = TickFormat::linear(&t);
        assert_eq!(labels(&f, &t), ["0.0", "2.5", "5.0", "7.5", "10.0"]);
        assert_eq!(f.axis_note(), None);
    }

    #[test]
    fn narrow_range_far_from_zero_gets_an_offset() {
        let t: Vec<f64> = (0..5).map(|i| 1000.0 + 1e-3 * i as f64).collect();
        let f = TickFormat::linear(&t);
        assert!(f.offset != 0.0, "{f:?}");
        let l = labels(&f, &t);
        let mut d = l.clone();
        d.dedup();
        assert_eq!(d.len(), 5, "{l:?}");
        assert!(f.axis_note().is_some_and(|n| n.contains("offset")));
    }

    #[test]
    fn log_labels() {
        let t = [1e-7, 2e-7, 5e-7, 1e-6, 2e-6];
        let f = TickFormat::logarithmic(&t);
        assert_eq!(labels(&f, &t), ["1e-7", "2e-7", "5e-7", "1e-6", "2e-6"]);
        let t = [1.0e-7, 1.5e-7, 2.0e-7];
        let f = TickFormat::logarithmic(&t);
        assert_eq!(labels(&f, &t), ["1e-7", "1.5e-7", "2e-7"]);
    }

    #[test]
    fn no_negative_zero() {
        let t = [-1e-17, 0.5, 1.0];
        let f = TickFormat::linear(&t);
        assert_eq!(f.label(-1e-17), "0.0");
    }

    proptest! {
        /// Evenly spaced ticks at any scale and offset get distinct labels.
        #[test]
        fn evenly_spaced_ticks_are_distinct(
            start in -1e6f64..1e6, step_exp in -12i32..6, mant in 1usize..4, n in 2usize..12
        ) {
            let step = [1.0, 2.0, 5.0][mant - 1] * 10f64.powi(step_exp);
            let t: Vec<f64> = (0..n).map(|i| start + step * i as f64).collect();
            let mut s = t.clone();
            s.dedup();
            prop_assume!(s.len() == n); // the step is representable at this magnitude
            let f = TickFormat::linear(&t);
            let mut l = labels(&f, &t);
            let n_labels = l.len();
            l.dedup();
            prop_assert_eq!(l.len(), n_labels, "{:?} from {:?} ({:?})", l, t, f);
            // every label reads back as its tick (to a thousandth of the step)
            for &v in &t {
                let shown: f64 = f.label(v).parse().unwrap();
                let x = (v - f.offset) / 10f64.powi(f.exponent);
                prop_assert!((shown - x).abs() <= 1e-3 * step / 10f64.powi(f.exponent));
            }
        }
    }
}
