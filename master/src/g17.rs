//! `%.17g` formatting (C printf, Python `'%.17g' % x`): 17 significant digits, the shortest of
//! fixed and exponent notation by C's rule, trailing zeros removed. The digits come from one
//! exact, correctly rounded `{:.16e}`, so the text is the same as C's and round-trips.

use std::fmt::Write;

/// Append `%.17g` of `v` to `out`; `scratch` is a reusable buffer.
pub fn push_g17(out: &mut String, v: f64, scratch: &mut String) {
    push_g(out, v, 17, scratch);
}

/// `%.<prec>g` of `v` (prec 1 ..= 17; Python's `f"{v:.4g}"` for a finite `v`) as a new string.
pub fn fmt_g(v: f64, prec: usize) -> String {
    let mut out = String::new();
    push_g(&mut out, v, prec.clamp(1, 17), &mut String::new());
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
    use super::{fmt_g, g17};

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
