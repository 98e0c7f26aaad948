//! Polar columns of Øye's dynamic-stall model, computed once per airfoil before a run.
//!
//! Following Hansen, Gaunaa and Madsen (2004), Risø-R-1354: the inviscid lift is the linear
//! lift curve through the zero-lift angle α0, C_l,inv = C_l,α (α − α0); Kirchhoff's flat-plate
//! relation C_l = C_l,inv ((1 + √f)/2)² gives the static separation function
//! f_st = (2 √(C_l / C_l,inv) − 1)², limited to 0..1 (0 where the ratio is below ¼); the fully
//! separated lift is C_l,fs = (C_l − f_st C_l,inv) / (1 − f_st), and C_l / 2 where the flow is
//! attached (f_st = 1, the limit of the same expression). Beyond ±45° from α0 the model is
//! switched off (f_st = 0, C_l,inv = C_l,fs = C_l), so that deep-stall and reversed flow see the
//! static polar whatever the lag.

/// Angle from α0 beyond which dynamic stall is off (rad).
pub const STALL_RANGE: f64 = 45.0 * std::f64::consts::PI / 180.0;
/// Half-width of the angle range about α0 of the lift-slope fit (rad).
pub const SLOPE_FIT_HALF_WIDTH: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// The dynamic-stall columns of one polar, one value per row.
#[derive(Clone, Debug, PartialEq)]
pub struct StallColumns {
    /// Zero-lift angle α0 (rad); `None` where the polar has no lift curve (a cylinder).
    pub alpha0: Option<f64>,
    /// Lift-curve slope C_l,α (1/rad), 0 without a lift curve.
    pub cl_alpha: f64,
    /// Static separation function (-).
    pub f_st: Vec<f64>,
    /// Fully separated lift coefficient (-).
    pub cl_fs: Vec<f64>,
    /// Inviscid lift coefficient (-).
    pub cl_inv: Vec<f64>,
}

/// Zero-lift angle (rad): the upward zero crossing of `cl` within ±20° nearest to 0.
fn zero_lift(alpha: &[f64], cl: &[f64]) -> Option<f64> {
    let lim = 20f64.to_radians();
    let mut best: Option<f64> = None;
    for i in 0..alpha.len().saturating_sub(1) {
        if alpha[i] >= -lim && alpha[i + 1] <= lim && cl[i] <= 0.0 && cl[i + 1] > 0.0 {
            let a0 = alpha[i] - cl[i] * (alpha[i + 1] - alpha[i]) / (cl[i + 1] - cl[i]);
            if best.is_none_or(|b| a0.abs() < b.abs()) {
                best = Some(a0);
            }
        }
    }
    best
}

/// The dynamic-stall columns of a polar given by `alpha` (rad, increasing) and `cl` (-).
pub fn stall_columns(alpha: &[f64], cl: &[f64]) -> StallColumns {
    let off = StallColumns {
        alpha0: None,
        cl_alpha: 0.0,
        f_st: vec![1.0; alpha.len()],
        cl_fs: cl.to_vec(),
        cl_inv: cl.to_vec(),
    };
    let Some(a0) = zero_lift(alpha, cl) else {
        return off;
    };
    // Least-squares slope of the rows near α0.
    let near: Vec<(f64, f64)> = alpha
        .iter()
        .zip(cl)
        .filter(|(a, _)| (**a - a0).abs() <= SLOPE_FIT_HALF_WIDTH)
        .map(|(a, c)| (*a - a0, *c))
        .collect();
    let sxx: f64 = near.iter().map(|(x, _)| x * x).sum();
    let sxy: f64 = near.iter().map(|(x, y)| x * y).sum();
    if near.len() < 2 || sxx <= 0.0 || sxy <= 0.0 {
        return off;
    }
    let slope = sxy / sxx;
    let mut f_st = Vec::with_capacity(alpha.len());
    let mut cl_fs = Vec::with_capacity(alpha.len());
    let mut cl_inv = Vec::with_capacity(alpha.len());
    for (&a, &c) in alpha.iter().zip(cl) {
        if (a - a0).abs() > STALL_RANGE {
            f_st.push(0.0);
            cl_fs.push(c);
            cl_inv.push(c);
            continue;
        }
        let inv = slope * (a - a0);
        let f = if inv.abs() < 1e-9 {
            1.0
        } else {
            let ratio = c / inv;
            if ratio <= 0.25 {
                0.0
            } else {
                ((2.0 * ratio.sqrt() - 1.0).powi(2)).min(1.0)
            }
        };
        f_st.push(f);
        cl_fs.push(if f < 1.0 {
            (c - f * inv) / (1.0 - f)
        } else {
            0.5 * c
        });
        cl_inv.push(inv);
    }
    StallColumns {
        alpha0: Some(a0),
        cl_alpha: slope,
        f_st,
        cl_fs,
        cl_inv,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polar built from Kirchhoff's relation with a known separation function gives that
    /// function back.
    #[test]
    fn kirchhoff_polar_gives_its_separation_function_back() {
        let a0 = -2f64.to_radians();
        let slope = 2.0 * std::f64::consts::PI;
        let f_of = |a: f64| {
            let x = (a - a0).abs().to_degrees();
            if x < 8.0 {
                1.0
            } else {
                (-(x - 8.0) / 6.0).exp()
            }
        };
        let alpha: Vec<f64> = (-40..=40).map(|d| (d as f64).to_radians()).collect();
        let cl: Vec<f64> = alpha
            .iter()
            .map(|&a| slope * (a - a0) * ((1.0 + f_of(a).sqrt()) / 2.0).powi(2))
            .collect();
        let s = stall_columns(&alpha, &cl);
        assert!((s.alpha0.unwrap() - a0).abs() < 1e-12);
        assert!((s.cl_alpha - slope).abs() < 1e-9 * slope);
        for (i, &a) in alpha.iter().enumerate() {
            let f = f_of(a);
            // Where Kirchhoff's (2√r − 1) is negative (f from the other root) the model takes 0;
            // the test polar keeps (1 + √f)/2 ≥ ½, so r ≥ ¼ and every row is recovered.
            assert!(
                (s.f_st[i] - f).abs() < 1e-9,
                "row {i}: {} vs {f}",
                s.f_st[i]
            );
            let back = s.f_st[i] * s.cl_inv[i] + (1.0 - s.f_st[i]) * s.cl_fs[i];
            if s.f_st[i] < 1.0 {
                assert!((back - cl[i]).abs() < 1e-9, "static identity at row {i}");
            }
        }
    }

    /// A polar without lift (a cylinder) switches the model off.
    #[test]
    fn cylinder_has_no_dynamic_stall() {
        let alpha: Vec<f64> = (-180..=180)
            .step_by(10)
            .map(|d| (d as f64).to_radians())
            .collect();
        let cl = vec![0.0; alpha.len()];
        let s = stall_columns(&alpha, &cl);
        assert!(s.alpha0.is_none());
        assert!(s.f_st.iter().all(|&f| f == 1.0));
        assert_eq!(s.cl_inv, cl);
    }
}
