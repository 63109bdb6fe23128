//! `%.17g` formatting (C printf, Python `'%.17g' % x`): 17 significant digits, the shortest of
//! fixed and exponent notation by C's rule, trailing zeros removed. The digits come from one
//! exact, correctly rounded `{:.16e}`, so the text is the same as C's and round-trips.

use std::fmt::Write;

/// Append `%.17g` of `v` to `out`; `scratch` is a reusable buffer.
pub fn push_g17(out: &mut String, v: f64, scratch: &mut String) {
    push_g(out, v, 17, scratch);
}

/// `%.<prec>g` of `v` (prec 1 ..= 17) as a new string, as Python's `f"{v:.4g}"` writes it
/// (`nan`, `inf`, `-inf` for the non-finite).
pub fn fmt_g(v: f64, prec: usize) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    let mut out = String::new();
    push_g(&mut out, v, prec.clamp(1, 17), &mut String::new());
    out
}

/// Python's `repr` of a float: the shortest digits that read back as `v`, in fixed notation
/// for exponents -4 ..= 15 (`0.001`, `3.0`, `1234.5`), else in exponent notation (`1e-05`,
/// `1.5e+16`); `nan`, `inf`, `-inf`.
pub fn py_repr(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    // Rust's `{:e}` is the shortest round-trip digits: "d.ddde<exp>"
    let s = format!("{v:e}");
    let (mant, exp) = s.split_once('e').unwrap_or((s.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let digits: String = mant.chars().filter(|c| c.is_ascii_digit()).collect();
    let mut out = String::with_capacity(24);
    if neg {
        out.push('-');
    }
    if (-4..16).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            if digits.len() <= int_len {
                out.push_str(&digits);
                out.extend(std::iter::repeat_n('0', int_len - digits.len()));
                out.push_str(".0");
            } else {
                out.push_str(&digits[..int_len]);
                out.push('.');
                out.push_str(&digits[int_len..]);
            }
        } else {
            out.push_str("0.");
            out.extend(std::iter::repeat_n('0', (-exp - 1) as usize));
            out.push_str(&digits);
        }
    } else {
        out.push_str(&digits[..1]);
        if digits.len() > 1 {
            out.push('.');
            out.push_str(&digits[1..]);
        }
        let _ = write!(
            out,
            "e{}{:02}",
            if exp < 0 { '-' } else { '+' },
            exp.unsigned_abs()
        );
    }
    out
}

fn push_g(out: &mut String, v: f64, prec: usize, scratch: &mut String) {
    if v.is_nan() {
        out.push_str(if v.is_sign_negative() { "-nan" } else { "nan" });
        return;
    }
    if v.is_infinite() {
        out.push_str(if v < 0.0 { "-inf" } else { "inf" });
        return;
    }
    scratch.clear();
    let _ = write!(scratch, "{v:.*e}", prec - 1);
    let (mant, exp) = scratch.split_once('e').unwrap_or((scratch.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    // prec digits: mant is "d.ddd..."
    let mut buf = [b'0'; 17];
    let digits = &mut buf[..prec];
    let mut n = 0;
    for b in mant.bytes().filter(|b| b.is_ascii_digit()) {
        if n < prec {
            digits[n] = b;
            n += 1;
        }
    }
    if neg {
        out.push('-');
    }
    let push = |out: &mut String, d: &[u8]| {
        for &b in d {
            out.push(b as char);
        }
    };
    if (-4..prec as i32).contains(&exp) {
        if exp >= 0 {
            let int_len = exp as usize + 1;
            push(out, &digits[..int_len]);
            let frac = &digits[int_len..];
            let keep = frac.iter().rposition(|&b| b != b'0').map_or(0, |i| i + 1);
            if keep > 0 {
                out.push('.');
                push(out, &frac[..keep]);
            }
        } else {
            let keep = digits.iter().rposition(|&b| b != b'0').map_or(0, |i| i + 1);
            out.push_str("0.");
            for _ in 0..(-exp - 1) {
                out.push('0');
            }
            push(out, &digits[..keep]);
        }
    } else {
        push(out, &digits[..1]);
        let frac = &digits[1..];
        let keep = frac.iter().rposition(|&b| b != b'0').map_or(0, |i| i + 1);
        if keep > 0 {
            out.push('.');
            push(out, &frac[..keep]);
        }
        out.push('e');
        out.push(if exp < 0 { '-' } else { '+' });
        let e = exp.unsigned_abs();
        if e < 10 {
            out.push('0');
        }
        let _ = write!(out, "{e}");
    }
}

/// `%.17g` of `v` as a new string.
pub fn g17(v: f64) -> String {
    let mut out = String::new();
    push_g17(&mut out, v, &mut String::new());
    out
}

#[cfg(test)]
mod tests {
    use super::{fmt_g, g17, py_repr};

    #[test]
    fn repr_matches_python() {
        // expected strings are Python's repr(x)
        let cases: &[(f64, &str)] = &[
            (0.0, "0.0"),
            (-0.0, "-0.0"),
            (1.0, "1.0"),
            (1.25, "1.25"),
            (0.001, "0.001"),
            (0.0001, "0.0001"),
            (1e-5, "1e-05"),
            (1.5e-7, "1.5e-07"),
            (0.1 + 0.2, "0.30000000000000004"),
            (123456.789, "123456.789"),
            (1e15, "1000000000000000.0"),
            (1234567890123456.0, "1234567890123456.0"),
            (1e16, "1e+16"),
            (1.5e16, "1.5e+16"),
            (1e100, "1e+100"),
            (-2.5e-300, "-2.5e-300"),
            (5e-324, "5e-324"),
            (1.7976931348623157e308, "1.7976931348623157e+308"),
            (f64::NAN, "nan"),
            (f64::NEG_INFINITY, "-inf"),
            (0.9999999999999999, "0.9999999999999999"),
        ];
        for &(v, want) in cases {
            assert_eq!(py_repr(v), want, "py_repr({v:e})");
        }
        assert_eq!(fmt_g(f64::NAN, 4), "nan");
        assert_eq!(fmt_g(-f64::NAN, 4), "nan");
    }

    #[test]
    fn short_precisions_match_python() {
        // expected strings are Python's f"{x:.4g}" / f"{x:g}"
        let cases: &[(f64, usize, &str)] = &[
            (4.123456, 4, "4.123"),
            (0.2, 6, "0.2"),
            (1.0, 6, "1"),
            (12345.0, 4, "1.234e+04"),
            (0.000123456, 4, "0.0001235"),
            (0.5, 4, "0.5"),
            (99999.5, 4, "1e+05"),
        ];
        for &(v, p, want) in cases {
            assert_eq!(fmt_g(v, p), want, "fmt_g({v:e}, {p})");
        }
    }

    #[test]
    fn matches_c_printf() {
        // expected strings are Python's '%.17g' % x
        let cases: &[(f64, &str)] = &[
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (120.0, "120"),
            (0.1, "0.10000000000000001"),
            (0.001, "0.001"),
            (1e-5, "1.0000000000000001e-05"),
            (0.0001, "0.0001"),
            (2.5e-4, "0.00025000000000000001"),
            (1e17, "1e+17"),
            (1.2345e16, "12345000000000000"),
            (-3.141592653589794, "-3.141592653589794"),
            (6.02214076e23, "6.0221407599999999e+23"),
            (5e-324, "4.9406564584124654e-324"),
            (1.7976931348623157e308, "1.7976931348623157e+308"),
            (9.999999999999999e-5, "9.9999999999999991e-05"),
            (0.30000000000000004, "0.30000000000000004"),
            (100.0, "100"),
            (f64::NAN, "nan"),
            (f64::INFINITY, "inf"),
        ];
        for &(v, want) in cases {
            assert_eq!(g17(v), want, "g17({v:e})");
        }
    }
}
