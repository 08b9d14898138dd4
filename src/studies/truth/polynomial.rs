//! Real roots of polynomials on an interval, to f64 rounding: the roots of the derivative split the interval
//! into monotonic pieces, and each piece whose ends differ in sign holds exactly one root, found by Newton steps
//! kept inside a shrinking bracket. Used for the ray-torus quartic, where closed forms (Ferrari) lose digits.

/// The value of the polynomial with coefficients `c` (constant first) at `x`.
pub fn eval(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * x + k)
}

fn derivative(c: &[f64]) -> Vec<f64> {
    c.iter().enumerate().skip(1).map(|(i, &k)| i as f64 * k).collect()
}

/// The real roots of `c[0] + c[1] x + … + c[n] x^n` in `[lo, hi]`, ascending. A root of even multiplicity that
/// touches zero without a sign change is found only where it is exactly zero at a critical point.
pub fn roots_in(c: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut c = c.to_vec();
    while c.len() > 1 && c.last() == Some(&0.0) {
        c.pop();
    }
    match c.len() {
        0 | 1 => return Vec::new(),
        2 => {
            let x = -c[0] / c[1];
            return if (lo..=hi).contains(&x) { vec![x] } else { Vec::new() };
        }
        _ => {}
    }
    let mut knots = vec![lo];
    knots.extend(roots_in(&derivative(&c), lo, hi).into_iter().filter(|&x| x > lo && x < hi));
    knots.push(hi);
    let mut roots: Vec<f64> = Vec::new();
    for pair in knots.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (fa, fb) = (eval(&c, a), eval(&c, b));
        let root = if fa == 0.0 {
            Some(a)
        } else if fa.signum() != fb.signum() {
            Some(bracketed(&c, a, b, fa))
        } else {
            None
        };
        if let Some(x) = root.filter(|x| roots.last() != Some(x)) {
            roots.push(x);
        }
    }
    if eval(&c, hi) == 0.0 && roots.last() != Some(&hi) {
        roots.push(hi);
    }
    roots
}

/// The single root in `[a, b]` of a polynomial monotonic there, with `f(a) = fa` and a sign change.
fn bracketed(c: &[f64], mut a: f64, mut b: f64, fa: f64) -> f64 {
    let dc = derivative(c);
    let rising = fa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..200 {
        let f = eval(c, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == rising {
            a = x;
        } else {
            b = x;
        }
        let df = eval(&dc, x);
        let newton = x - f / df;
        let next = if df != 0.0 && newton > a && newton < b { newton } else { 0.5 * (a + b) };
        if next == x || b - a <= f64::EPSILON * a.abs().max(b.abs()) {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_roots(roots: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in roots {
            let mut next = vec![0.0; c.len() + 1];
            for (i, &k) in c.iter().enumerate() {
                next[i + 1] += k;
                next[i] -= r * k;
            }
            c = next;
        }
        c
    }

    #[test]
    fn finds_every_simple_root_to_rounding() {
        for roots in [vec![-2.0, 0.5], vec![-3.0, -1.0, 2.0], vec![0.1, 0.2, 0.3, 7.0], vec![-1.0, 1e-3, 1.5, 1.5001]] {
            let found = roots_in(&from_roots(&roots), -10.0, 10.0);
            assert_eq!(found.len(), roots.len(), "{roots:?} -> {found:?}");
            for (f, r) in found.iter().zip(&roots) {
                assert!((f - r).abs() < 1e-9 * r.abs().max(1.0), "{roots:?} -> {found:?}");
            }
        }
    }

    #[test]
    fn keeps_to_the_interval_and_handles_no_roots() {
        assert_eq!(roots_in(&from_roots(&[-5.0, 1.0, 5.0]), 0.0, 2.0).len(), 1);
        assert!(roots_in(&[1.0, 0.0, 1.0], -10.0, 10.0).is_empty());
        assert!(roots_in(&[3.0], -1.0, 1.0).is_empty());
        let double = roots_in(&from_roots(&[1.0, 1.0]), -10.0, 10.0);
        assert_eq!(double, vec![1.0], "a double root is found at the derivative's root");
    }
}
