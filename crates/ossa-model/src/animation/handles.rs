//! Computed Bézier handles: auto (Catmull–Rom slopes), auto-clamped (no overshoot) and vector.
//! Handles sit a third of the neighbouring interval away from their key, so a segment whose both
//! ends are computed has time linear in the curve parameter.

use super::key::{Handle, HandleType, Key};

/// Recomputes the handles of every key whose handle type is computed; stored (free, aligned)
/// handles are left as they are.
pub fn update_handles(keys: &mut [Key]) {
    let n = keys.len();
    for k in 0..n {
        let ty = keys[k].handle_type;
        if !ty.is_computed() {
            continue;
        }
        let prev = (k > 0).then(|| (keys[k - 1].time, keys[k - 1].value));
        let next = (k + 1 < n).then(|| (keys[k + 1].time, keys[k + 1].value));
        let (left, right) = computed_handles(ty, (keys[k].time, keys[k].value), prev, next);
        keys[k].left = left;
        keys[k].right = right;
    }
}

/// The handles of a key at `cur` with neighbours `prev` and `next` (time, value) for a computed
/// handle type. A missing side mirrors the other one (it never shapes a segment).
pub fn computed_handles(
    ty: HandleType,
    cur: (f64, f64),
    prev: Option<(f64, f64)>,
    next: Option<(f64, f64)>,
) -> (Handle, Handle) {
    let secant = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1) / (b.0 - a.0);
    let dl = prev.map(|p| cur.0 - p.0);
    let dr = next.map(|n| n.0 - cur.0);
    if ty == HandleType::Vector {
        let left = prev.map(|p| Handle {
            dt: (p.0 - cur.0) / 3.0,
            dv: (p.1 - cur.1) / 3.0,
        });
        let right = next.map(|n| Handle {
            dt: (n.0 - cur.0) / 3.0,
            dv: (n.1 - cur.1) / 3.0,
        });
        return match (left, right) {
            (Some(l), Some(r)) => (l, r),
            (Some(l), None) => (
                l,
                Handle {
                    dt: -l.dt,
                    dv: -l.dv,
                },
            ),
            (None, Some(r)) => (
                Handle {
                    dt: -r.dt,
                    dv: -r.dv,
                },
                r,
            ),
            (None, None) => (Handle::default(), Handle::default()),
        };
    }
    let slope = match (prev, next) {
        (Some(p), Some(n)) => {
            let (sl, sr) = (secant(p, cur), secant(cur, n));
            let catmull = secant(p, n);
            if ty == HandleType::AutoClamped {
                if sl * sr <= 0.0 {
                    0.0
                } else {
                    // Bézier control values stay between the keys when |m| ≤ 3·|secant|.
                    let limit = 3.0 * sl.abs().min(sr.abs());
                    catmull.clamp(-limit, limit)
                }
            } else {
                catmull
            }
        }
        (Some(p), None) if ty == HandleType::Auto => secant(p, cur),
        (None, Some(n)) if ty == HandleType::Auto => secant(cur, n),
        _ => 0.0,
    };
    let (l, r) = match (dl, dr) {
        (Some(l), Some(r)) => (l, r),
        (Some(l), None) => (l, l),
        (None, Some(r)) => (r, r),
        (None, None) => (0.0, 0.0),
    };
    (
        Handle::with_slope(-l / 3.0, slope),
        Handle::with_slope(r / 3.0, slope),
    )
}

/// The other handle of an aligned key after `moved` was set: opposite direction, own length kept.
pub fn aligned_partner(moved: Handle, partner: Handle) -> Handle {
    let len = (moved.dt * moved.dt + moved.dv * moved.dv).sqrt();
    let partner_len = (partner.dt * partner.dt + partner.dv * partner.dv).sqrt();
    if len < 1e-300 {
        return partner;
    }
    let k = -partner_len / len;
    Handle {
        dt: moved.dt * k,
        dv: moved.dv * k,
    }
}
