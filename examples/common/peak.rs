//! The peak of a sampled curve, shared by the collision examples (`#[path]` module).

/// Maximum of the parabola through the largest sample and its two neighbours (the largest
/// sample itself at an end of the series or where the three are not concave; 0 for none).
pub fn parabolic_max(s: &[f64]) -> f64 {
    let Some((k, &m)) = s
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.partial_cmp(b.1).unwrap_or(std::cmp::Ordering::Equal))
    else {
        return 0.0;
    };
    if k == 0 || k + 1 >= s.len() {
        return m;
    }
    let (a, c) = (s[k - 1], s[k + 1]);
    let den = a - 2.0 * m + c;
    if den >= 0.0 {
        return m;
    }
    m - 0.125 * (c - a) * (c - a) / den
}
