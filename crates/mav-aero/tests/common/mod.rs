//! What the integration tests of mav-aero share.

use mav_aero::{Breakdown, Wrench};

/// How far two breakdowns, of a flow and of its mirror image (beta, p and r negated), are
/// from mirror images of each other, with the stators' and the motor's roll moments taken out
/// (they do not mirror: the motor turns one way): the largest of |X − X'|, |Z − Z'|, |M − M'|
/// and |Y + Y'|, |L + L'|, |N + N'|, and the scale `1 + |F| + |M|` of the first.
pub(crate) fn mirror_error(a: &Breakdown, b: &Breakdown) -> (f64, f64) {
    let without = |k: &Breakdown| {
        k.total()
            + Wrench {
                force_n: mav_frames::Vec3::ZERO,
                moment_nm: -k.motor.moment_nm - k.stators.moment_nm,
            }
    };
    let (wa, wb) = (without(a), without(b));
    let (f, g, m, n) = (wa.force_n, wb.force_n, wa.moment_nm, wb.moment_nm);
    let err = [
        f.x() - g.x(),
        f.z() - g.z(),
        m.y() - n.y(),
        f.y() + g.y(),
        m.x() + n.x(),
        m.z() + n.z(),
    ]
    .iter()
    .fold(0.0f64, |e, d| e.max(d.abs()));
    (err, 1.0 + f.norm() + m.norm())
}
