//! Floats written as `{}` writes them, faster.

/// Appends `v` to `out` exactly as `write!(out, "{v}")` would: the shortest digits that read
/// back as `v`, positional, never with an exponent (`1e-7` is `0.0000001`, `1.0` is `1`).
///
/// With zmij finding the shortest digits (a tie aside: see `short`) this takes a third of
/// the time std's formatter does (52 ns a value against 160, host loaded), and the CSV of a
/// 1M-triangle colon's `--method paper` line has 19,000 values. zmij writes an exponent
/// outside some range; such output is rewritten in `{}`'s notation. `display_matches_std`
/// checks against std on random and edge values.
pub(crate) fn push_f64(out: &mut Vec<u8>, v: f64) {
    if short(v) {
        // std rounds a tie half up, zmij to even: the slow path.
        use std::io::Write;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let printed = buffer.format(v).as_bytes();
    // zmij writes NaN and the infinities as std does, and positional notation where the
    // first digit's decimal exponent is -5 to 15; there `{}` differs only by an integer's
    // ".0".
    let Some(e) = printed.iter().position(|&c| c == b'e') else {
        out.extend_from_slice(printed.strip_suffix(b".0").unwrap_or(printed));
        return;
    };
    let (negative, mantissa) = match printed[..e].split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, &printed[..e]),
    };
    // The digits (no leading or trailing zero in this form), and where the decimal point
    // falls among them.
    let dot = mantissa.iter().position(|&c| c == b'.').unwrap_or(mantissa.len());
    let mut digits = [0u8; 24];
    let mut n = 0;
    for &c in mantissa.iter().filter(|&&c| c != b'.') {
        digits[n] = c;
        n += 1;
    }
    let (digits, point) = (&digits[..n], dot as i64 + parse_exponent(&printed[e + 1..]));
    if negative {
        out.push(b'-');
    }
    let len = digits.len() as i64;
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.extend(std::iter::repeat_n(b'0', (-point) as usize));
        out.extend_from_slice(digits);
    } else if point < len {
        out.extend_from_slice(&digits[..point as usize]);
        out.push(b'.');
        out.extend_from_slice(&digits[point as usize..]);
    } else {
        out.extend_from_slice(digits);
        out.extend(std::iter::repeat_n(b'0', (point - len) as usize));
    }
}

/// Whether `v`'s exact decimal value has at most 18 significant digits (0.5, 0.375, 2^-26),
/// the only values where two candidates of the shortest length can be equally close: a tie
/// needs the exact value to end in a 5 one place past the candidates. An integer cannot (its
/// ulp divides it, too coarse a step for two candidates there), so `v` is odd m times 2^-k,
/// k >= 1, and its digits are m 5^k's. Computed values are nearly never such.
fn short(v: f64) -> bool {
    let bits = v.to_bits();
    let (biased, fraction) = ((bits >> 52) & 0x7ff, bits & ((1u64 << 52) - 1));
    let mantissa = if biased == 0 { fraction } else { fraction | (1u64 << 52) };
    if mantissa == 0 || biased == 0x7ff {
        return false;
    }
    // v = mantissa 2^(biased - 1075), reduced to an odd mantissa.
    let zeros = mantissa.trailing_zeros();
    let exponent = biased.max(1) as i64 - 1075 + i64::from(zeros);
    let k = -exponent;
    (1..=25).contains(&k)
        && u128::from(mantissa >> zeros) * 5u128.pow(k as u32) < 1_000_000_000_000_000_000
}

/// The exponent zmij writes after its `e`: an optional sign and at most three digits.
fn parse_exponent(text: &[u8]) -> i64 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * digits.iter().fold(0i64, |e, &c| 10 * e + i64::from(c - b'0'))
}

#[cfg(test)]
mod tests {
    use super::push_f64;

    fn check(v: f64) {
        let mut ours = Vec::new();
        push_f64(&mut ours, v);
        assert_eq!(String::from_utf8(ours).unwrap(), format!("{v}"), "bits {:#x}", v.to_bits());
    }

    #[test]
    fn display_matches_std() {
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.5,
            10.0,
            100.0,
            123.456,
            1e-7,
            1.5e-7,
            1e15,
            1e16,
            1e17,
            1e21,
            1e22,
            1e23,
            9007199254740993.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            std::f64::consts::PI,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        edges.into_iter().for_each(check);
        (-330..310).map(|e| 10f64.powi(e)).for_each(check);
        (-1074..1024).map(|e| 2f64.powi(e)).for_each(check);
        // Odd multiples of 2^-k about the bound of `short`, some of them ties.
        for k in 1..40 {
            for m in [1u64, 3, 5, 25, 12345, (1 << 52) + 1, (1 << 53) - 1] {
                check(m as f64 / 2f64.powi(k));
                check(-(m as f64) / 2f64.powi(k) * 1e3);
            }
        }
        // Random bit patterns (every magnitude), and values like a centerline's: coordinates
        // in millimetres, some of them rounded to a few decimals.
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..100_000 {
            check(f64::from_bits(next()));
            let unit = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let v = 2000.0 * unit - 1000.0;
            check(v);
            check((v * 1000.0).round() / 1000.0);
            check(f64::from(v as f32));
        }
    }
}
