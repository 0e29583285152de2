//! Numbers as text: the shortest form that reads back to the same f64 (SPEC section 4).

/// Appends `x` in its shortest round-trip form: `0` for ±0, no trailing `.0`,
/// an exponent where that is shorter (`1e-7`). Non-finite values are written
/// as an empty field, since they mean "undefined".
pub fn push_f64(out: &mut Vec<u8>, x: f64) {
    if x == 0.0 {
        out.push(b'0');
        return;
    }
    if !x.is_finite() {
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
}

/// Appends `x`, or nothing (an empty field) for `None`.
pub fn push_opt(out: &mut Vec<u8>, x: Option<f64>) {
    if let Some(x) = x {
        push_f64(out, x);
    }
}

/// `x` as a `String` in the same form as [`push_f64`].
pub fn format_f64(x: f64) -> String {
    let mut v = Vec::with_capacity(24);
    push_f64(&mut v, x);
    String::from_utf8(v).expect("number text is ASCII")
}

/// Appends a non-negative integer.
pub fn push_usize(out: &mut Vec<u8>, n: usize) {
    out.extend_from_slice(itoa::Buffer::new().format(n).as_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn short_forms() {
        assert_eq!(format_f64(0.0), "0");
        assert_eq!(format_f64(-0.0), "0");
        assert_eq!(format_f64(30.48), "30.48");
        assert_eq!(format_f64(76.0), "76");
        assert_eq!(format_f64(-1e-7), "-1e-7");
        assert_eq!(
            format_f64(-std::f64::consts::FRAC_PI_2),
            "-1.5707963267948966"
        );
        assert_eq!(format_f64(f64::NAN), "");
    }

    proptest! {
        #[test]
        fn reads_back_to_the_same_f64(x in proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL) {
            let text = format_f64(x);
            prop_assert_eq!(text.parse::<f64>().unwrap(), x);
        }
    }
}
