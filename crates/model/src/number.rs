//! Numbers as hevis writes them.

/// The shortest text that reads back as `x` (what the csv crate writes for an `f64`; `inf`,
/// `-inf` and `NaN` as such).
pub fn format_float(x: f64) -> String {
    let mut buffer = ryu::Buffer::new();
    buffer.format(x).to_owned()
}

/// A number as a message shows it: plain decimal between 1e-6 and 1e16 in magnitude (and 0),
/// scientific beyond (`1e308`, not three hundred digits).
pub fn format_message(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-6..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn shortest_round_trip() {
        assert_eq!(super::format_float(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(super::format_float(25.0), "25.0");
        assert_eq!(super::format_float(f64::INFINITY), "inf");
    }

    #[test]
    fn messages_show_extremes_briefly() {
        assert_eq!(super::format_message(0.0), "0");
        assert_eq!(super::format_message(1.5), "1.5");
        assert_eq!(super::format_message(1e308), "1e308");
        assert_eq!(super::format_message(-5e-324), "-5e-324");
        assert_eq!(super::format_message(f64::INFINITY), "inf");
    }
}
