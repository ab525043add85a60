//! Dynamic modes: identification and characteristics.
//!
//! ```text
//! lambda = sigma + j omega_d
//! omega_n = |lambda|,  zeta = -sigma / omega_n,  omega_d = |Im lambda|
//! time constant T = -1 / sigma (thesis eq 4.52 convention: T = -1/s, negative if unstable)
//! time to half amplitude   t_half   = ln 2 / (-sigma)   (sigma < 0)
//! time to double amplitude t_double = ln 2 / sigma      (sigma > 0)
//! ```
//!
//! Identification rule (stated; eigenvalue order is otherwise unspecified):
//! * Longitudinal (`u, w, q, theta`, optionally `h`): eigenvalues with
//!   `|lambda| <= 1e-9 (1 + max |lambda|)` are the altitude mode. Of the remaining four, the two
//!   of largest modulus form the short period, the two of smallest modulus the phugoid (a
//!   complex pair is one oscillatory mode; two real roots are reported as two aperiodic roots
//!   of that mode).
//! * Lateral (`beta, p, r, phi, psi`): near-zero eigenvalues (same test) are the heading mode.
//!   Of the remaining four: if there is exactly one complex pair it is the Dutch roll, the real
//!   root of largest modulus the roll, the other the spiral. If there are two complex pairs,
//!   the pair whose eigenvector has the larger `(|beta| + |r|)/(|p| + |phi|)` share is the
//!   Dutch roll and the other is a coupled roll-spiral oscillation. With four real roots the
//!   largest modulus is the roll, the smallest the spiral, the middle two the (aperiodic)
//!   Dutch roll.
//! * Hover ([`hover_modes`], the 12 states of `nonlinear::rotation`): the states are grouped
//!   by axis, heave `{u}`, spin `{p, rot_x}`, tilt about body y `{w, q, rot_y}`, tilt about
//!   body z `{v, r, rot_z}`, position `{north, east}`, altitude `{h}`. If `A` is block
//!   triangular in these groups (no chain of couplings above `1e-9 max|A_ij|` leads from a
//!   group back to itself; a symmetric vehicle in hover), the eigenvalues of `A` are exactly
//!   those of the groups' diagonal blocks, and each block's roots are its group's mode: this
//!   keeps the repeated, defective zero roots of the integrator chains (tilt -> velocity ->
//!   position) exact, where the eigenvalues of the full `A` split them by `eps^(1/3)`.
//!   Otherwise (the axes couple both ways) each eigenvalue of `A` goes to the group with the
//!   largest sum of eigenvector magnitudes over its states.

use crate::error::{LinearError, Result};
use crate::linalg::C64;
use crate::state_space::{Eigen, StateSpace};
use core::f64::consts::LN_2;

/// Which mode an eigenvalue belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModeKind {
    /// Longitudinal short period.
    ShortPeriod,
    /// Longitudinal phugoid.
    Phugoid,
    /// Altitude (integrator) mode.
    Altitude,
    /// Lateral Dutch roll.
    DutchRoll,
    /// Lateral roll subsidence.
    Roll,
    /// Lateral spiral.
    Spiral,
    /// Coupled roll-spiral oscillation (only when the lateral roots form two complex pairs).
    RollSpiral,
    /// Heading (integrator) mode.
    Heading,
    /// Hover: heave, the translation along body x (the fan axis, vertical in hover) and its
    /// damping (state `u`).
    Heave,
    /// Hover: spin about body x, the fan axis (states `p`, `rot_x`).
    Spin,
    /// Hover: tilt about body y with the translation along body z that the tilted thrust
    /// drives (states `w`, `q`, `rot_y`; the "pendulum" of a hovering helicopter).
    TiltBodyY,
    /// Hover: tilt about body z with the translation along body y (states `v`, `r`, `rot_z`).
    TiltBodyZ,
    /// Hover: horizontal position (integrator) mode (states `north`, `east`).
    Position,
}

/// One mode: an eigenvalue (upper half plane for a pair) and its eigenvector.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicMode {
    /// The mode's identity.
    pub kind: ModeKind,
    /// Eigenvalue (for a complex pair, the member with positive imaginary part).
    pub eigenvalue: C64,
    /// Unit-norm eigenvector of `eigenvalue` (its phase as [`crate::StateSpace::eigen`]
    /// gives it: the largest-modulus entry real and positive on the kernel path).
    pub eigenvector: Vec<C64>,
}

impl DynamicMode {
    /// `true` for a complex pair.
    pub fn is_oscillatory(&self) -> bool {
        self.eigenvalue.im != 0.0
    }
    /// Natural frequency `|lambda|` (rad/s).
    pub fn natural_frequency(&self) -> f64 {
        self.eigenvalue.norm()
    }
    /// Damping ratio `-Re(lambda)/|lambda|` (+-1 for a real root, NaN for lambda = 0).
    pub fn damping_ratio(&self) -> f64 {
        -self.eigenvalue.re / self.eigenvalue.norm()
    }
    /// Damped frequency `|Im lambda|` (rad/s).
    pub fn damped_frequency(&self) -> f64 {
        self.eigenvalue.im.abs()
    }
    /// Period `2 pi / omega_d` (s) (infinite for a real root).
    pub fn period(&self) -> f64 {
        core::f64::consts::TAU / self.damped_frequency()
    }
    /// Time constant `-1/Re(lambda)` (s) (thesis convention; negative if unstable).
    pub fn time_constant(&self) -> f64 {
        -1.0 / self.eigenvalue.re
    }
    /// Time to half amplitude `ln2 / -Re(lambda)` (s), `None` if not decaying.
    pub fn time_to_half(&self) -> Option<f64> {
        (self.eigenvalue.re < 0.0).then(|| LN_2 / -self.eigenvalue.re)
    }
    /// Time to double amplitude `ln2 / Re(lambda)` (s), `None` if not growing.
    pub fn time_to_double(&self) -> Option<f64> {
        (self.eigenvalue.re > 0.0).then(|| LN_2 / self.eigenvalue.re)
    }
}

/// Modes found in a system, in the order of the identification rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// The modes (a complex pair appears once; two real roots of one mode appear twice).
    pub modes: Vec<DynamicMode>,
}

impl Modes {
    /// The first mode of a kind.
    pub fn get(&self, kind: ModeKind) -> Option<&DynamicMode> {
        self.modes.iter().find(|m| m.kind == kind)
    }
    /// All modes of a kind.
    pub fn all(&self, kind: ModeKind) -> impl Iterator<Item = &DynamicMode> {
        self.modes.iter().filter(move |m| m.kind == kind)
    }
}

/// The state groups of [`hover_modes`], in the order of its result.
#[cfg(feature = "nonlinear")]
const HOVER_GROUPS: [(ModeKind, &[usize]); 6] = {
    use crate::nonlinear::rotation as x;
    [
        (ModeKind::Heave, &[x::U]),
        (ModeKind::Spin, &[x::P, x::ROT_X]),
        (ModeKind::TiltBodyY, &[x::W, x::Q, x::ROT_Y]),
        (ModeKind::TiltBodyZ, &[x::V, x::R, x::ROT_Z]),
        (ModeKind::Position, &[x::NORTH, x::EAST]),
        (ModeKind::Altitude, &[x::H]),
    ]
};

/// Identifies the hover modes of a 12-state model on the attitude-error state of
/// [`crate::nonlinear::rotation`] (labels [`crate::nonlinear::rotation::STATES`], as
/// [`crate::nonlinear::linearize_hover`] gives it), by the rule of the module docs. The
/// modes come group by group (heave, spin, tilt about y, tilt about z, position, altitude),
/// each group's roots by ascending modulus; a complex pair appears once. Each mode's
/// eigenvector is that of the eigenvalue of the full `A` nearest to its root (for a repeated
/// root, one vector of its eigenspace: a defective root has fewer vectors than roots).
///
/// # Errors
/// [`LinearError::DimensionMismatch`] unless the system has 12 states,
/// [`LinearError::UnknownLabel`] for a state label other than those of
/// [`crate::nonlinear::rotation::STATES`] (the first that differs),
/// [`LinearError::EigenNotConverged`].
#[cfg(feature = "nonlinear")]
pub fn hover_modes(sys: &StateSpace) -> Result<Modes> {
    use crate::nonlinear::rotation;
    use nalgebra::DMatrix;
    let n = sys.n_states();
    if n != rotation::N_STATES {
        return Err(LinearError::DimensionMismatch {
            name: "A (hover)",
            rows: n,
            cols: n,
            expected_rows: rotation::N_STATES,
            expected_cols: rotation::N_STATES,
        });
    }
    if let Some(label) = sys
        .states()
        .iter()
        .zip(rotation::STATES)
        .find_map(|(got, want)| (got != want).then(|| got.clone()))
    {
        return Err(LinearError::UnknownLabel {
            kind: "state",
            label,
        });
    }
    let a = sys.a();
    let e = sys.eigen()?;
    let tol = 1e-9 * a.amax();
    // depends[g][h]: the derivative of a state of group g depends on a state of group h
    let mut depends = [[false; 6]; 6];
    for (g, (_, rows)) in HOVER_GROUPS.iter().enumerate() {
        for (h, (_, cols)) in HOVER_GROUPS.iter().enumerate() {
            depends[g][h] = g != h
                && rows
                    .iter()
                    .any(|&i| cols.iter().any(|&j| a[(i, j)].abs() > tol));
        }
    }
    let mut used = vec![false; n];
    let mut nearest = |z: C64| {
        let k = (0..n).filter(|&k| !used[k]).min_by(|&i, &j| {
            (e.values[i] - z)
                .norm()
                .total_cmp(&(e.values[j] - z).norm())
        });
        if let Some(k) = k {
            used[k] = true;
        }
        k.map_or_else(Vec::new, |k| column(&e, k))
    };
    let mut modes = Vec::new();
    if acyclic(&depends) {
        for (kind, states) in HOVER_GROUPS {
            let m = states.len();
            let block = DMatrix::from_fn(m, m, |i, j| a[(states[i], states[j])]);
            let zero = DMatrix::zeros(m, 1);
            let sub = StateSpace::new(block, zero, DMatrix::identity(m, m), DMatrix::zeros(m, 1))?;
            let roots = sub.eigen()?.values;
            for z in roots {
                let eigenvector = nearest(z);
                if z.im < 0.0 {
                    continue; // the pair's upper member carries the mode
                }
                modes.push(DynamicMode {
                    kind,
                    eigenvalue: z,
                    eigenvector,
                });
            }
        }
    } else {
        let all: Vec<usize> = (0..n).collect();
        let reps = representatives(&e, &all);
        let group_of = |k: usize| {
            let v = e.vectors.column(k);
            let share = |s: &[usize]| s.iter().map(|&i| v[i].norm()).sum::<f64>();
            (0..HOVER_GROUPS.len())
                .max_by(|&x, &y| share(HOVER_GROUPS[x].1).total_cmp(&share(HOVER_GROUPS[y].1)))
        };
        for (g, (kind, _)) in HOVER_GROUPS.iter().enumerate() {
            for &k in reps.iter().filter(|&&k| group_of(k) == Some(g)) {
                modes.push(DynamicMode {
                    kind: *kind,
                    eigenvalue: e.values[k],
                    eigenvector: column(&e, k),
                });
            }
        }
    }
    Ok(Modes { modes })
}

/// `true` if the dependency graph of the groups has no cycle (Kahn's elimination).
#[cfg(feature = "nonlinear")]
fn acyclic(depends: &[[bool; 6]; 6]) -> bool {
    let mut removed = [false; 6];
    for _ in 0..6 {
        // a group none of whose remaining dependencies is left can go
        let Some(g) = (0..6).find(|&g| !removed[g] && (0..6).all(|h| removed[h] || !depends[g][h]))
        else {
            return false;
        };
        removed[g] = true;
    }
    true
}

fn column(e: &Eigen, k: usize) -> Vec<C64> {
    e.vectors.column(k).iter().copied().collect()
}

fn split(e: &Eigen) -> (Vec<usize>, Vec<usize>) {
    let big = e.values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = 1e-9 * (1.0 + big);
    (0..e.values.len()).partition(|&k| e.values[k].norm() <= tol)
}

/// One entry per mode: complex pairs keep only the member with `im > 0`.
fn representatives(e: &Eigen, idx: &[usize]) -> Vec<usize> {
    idx.iter()
        .copied()
        .filter(|&k| e.values[k].im >= 0.0)
        .collect()
}

/// Identifies the longitudinal modes of a `u, w, q, theta (, h)` model.
///
/// # Errors
/// [`LinearError::DimensionMismatch`] unless the system has 4 or 5 states,
/// [`LinearError::EigenNotConverged`].
pub fn longitudinal_modes(sys: &StateSpace) -> Result<Modes> {
    let n = sys.n_states();
    if n != 4 && n != 5 {
        return Err(LinearError::DimensionMismatch {
            name: "A (longitudinal)",
            rows: n,
            cols: n,
            expected_rows: 4,
            expected_cols: 4,
        });
    }
    let e = sys.eigen()?;
    let (zero, mut rest) = split(&e);
    let mut modes = Vec::new();
    // If fewer than n-4 roots are (numerically) zero, the smallest ones are the altitude mode.
    let mut zero = zero;
    rest.sort_by(|&a, &b| e.values[a].norm().total_cmp(&e.values[b].norm()));
    while rest.len() > 4 {
        zero.push(rest.remove(0));
    }
    for &k in &zero {
        modes.push(DynamicMode {
            kind: ModeKind::Altitude,
            eigenvalue: e.values[k],
            eigenvector: column(&e, k),
        });
    }
    // rest: ascending modulus; first two phugoid, last two short period
    let (ph, sp) = rest.split_at(rest.len().min(2));
    for (kind, set) in [(ModeKind::ShortPeriod, sp), (ModeKind::Phugoid, ph)] {
        for k in representatives(&e, set) {
            modes.push(DynamicMode {
                kind,
                eigenvalue: e.values[k],
                eigenvector: column(&e, k),
            });
        }
    }
    Ok(Modes { modes })
}

/// Identifies the lateral-directional modes of a `beta, p, r, phi, psi` model.
///
/// # Errors
/// [`LinearError::DimensionMismatch`] unless the system has 5 states,
/// [`LinearError::EigenNotConverged`].
pub fn lateral_modes(sys: &StateSpace) -> Result<Modes> {
    let n = sys.n_states();
    if n != 5 {
        return Err(LinearError::DimensionMismatch {
            name: "A (lateral)",
            rows: n,
            cols: n,
            expected_rows: 5,
            expected_cols: 5,
        });
    }
    let e = sys.eigen()?;
    let (mut zero, mut rest) = split(&e);
    rest.sort_by(|&a, &b| e.values[a].norm().total_cmp(&e.values[b].norm()));
    while rest.len() > 4 {
        zero.push(rest.remove(0));
    }
    let mut modes = Vec::new();
    let mk = |kind, k: usize| DynamicMode {
        kind,
        eigenvalue: e.values[k],
        eigenvector: column(&e, k),
    };
    let complex: Vec<usize> = rest
        .iter()
        .copied()
        .filter(|&k| e.values[k].im > 0.0)
        .collect();
    let real: Vec<usize> = rest
        .iter()
        .copied()
        .filter(|&k| e.values[k].im == 0.0)
        .collect();
    match complex.len() {
        1 => {
            modes.push(mk(ModeKind::DutchRoll, complex[0]));
            if let (Some(&roll), Some(&spiral)) = (real.last(), real.first()) {
                modes.push(mk(ModeKind::Roll, roll));
                if spiral != roll {
                    modes.push(mk(ModeKind::Spiral, spiral));
                }
            }
        }
        2 => {
            let share = |k: usize| {
                let v = e.vectors.column(k);
                (v[0].norm() + v[2].norm()) / (v[1].norm() + v[3].norm()).max(f64::MIN_POSITIVE)
            };
            let (dr, rs) = if share(complex[0]) >= share(complex[1]) {
                (complex[0], complex[1])
            } else {
                (complex[1], complex[0])
            };
            modes.push(mk(ModeKind::DutchRoll, dr));
            modes.push(mk(ModeKind::RollSpiral, rs));
        }
        _ => {
            // all real: largest = roll, smallest = spiral, middle = aperiodic Dutch roll
            if let Some(&roll) = real.last() {
                modes.push(mk(ModeKind::Roll, roll));
            }
            for &k in real.iter().skip(1).take(real.len().saturating_sub(2)) {
                modes.push(mk(ModeKind::DutchRoll, k));
            }
            if real.len() > 1 {
                modes.push(mk(ModeKind::Spiral, real[0]));
            }
        }
    }
    for &k in &zero {
        modes.push(mk(ModeKind::Heading, k));
    }
    Ok(Modes { modes })
}
