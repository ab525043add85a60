//! The spec's curves by role, and compiled for the hot path.
//!
//! ```text
//! CurveSet<C> = wing_body [C_L, C_D, C_m, C_y, C_l, C_n], horizontal_tail, vertical_tail
//!               { lift, drag, moment? }, stators [C_D,S, C_l,S]
//! Compiled:  every curve a polynomial of degree <= 3  -> CurveSet<Cubic> (zero-padded)
//!            ... and every one extrapolates           -> CurveSet<Extrapolating> (no branch
//!                                                        on the out-of-range policy)
//!            otherwise                                -> None (the spec's curves as they are)
//! ```

use crate::curve::{Cubic, Curve, Extrapolating};
use crate::spec::{AeroSpec, DuctSurface};

/// The curves compiled for the hot path: when every one is a polynomial of degree <= 3 (the
/// thesis's are), padded cubics, without a policy branch if every one extrapolates (the
/// thesis's do); otherwise the spec's curves are evaluated as they are.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Compiled {
    Extrapolating(CurveSet<Extrapolating>),
    Cubic(CurveSet<Cubic>),
    None,
}

impl Compiled {
    pub(crate) fn of(spec: &AeroSpec) -> Self {
        match CurveSet::of(spec).map(|c| Cubic::compile(c)) {
            Some(cubic) => match cubic.map(Extrapolating::new) {
                Some(e) => Compiled::Extrapolating(e),
                None => Compiled::Cubic(cubic),
            },
            None => Compiled::None,
        }
    }
}

/// The curves of a build-up by role: the spec's own (`&Curve`) or compiled ([`Cubic`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CurveSet<C> {
    /// Wing-body lift, drag, pitch (alpha); side, roll, yaw (beta).
    pub(crate) wing_body: [C; 6],
    pub(crate) horizontal_tail: SurfaceCurves<C>,
    pub(crate) vertical_tail: SurfaceCurves<C>,
    /// Stator drag and roll.
    pub(crate) stators: [C; 2],
}

/// The curves of one duct surface (HT or VT).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SurfaceCurves<C> {
    pub(crate) lift: C,
    pub(crate) drag: C,
    pub(crate) moment: Option<C>,
}

impl<'a> CurveSet<&'a Curve> {
    /// The spec's own curves.
    pub(crate) fn of(spec: &'a AeroSpec) -> Self {
        let wb = &spec.wing_body;
        let surface = |s: &'a DuctSurface| SurfaceCurves {
            lift: &s.lift,
            drag: &s.drag,
            moment: s.moment.as_ref(),
        };
        CurveSet {
            wing_body: [&wb.lift, &wb.drag, &wb.pitch, &wb.side, &wb.roll, &wb.yaw],
            horizontal_tail: surface(&spec.horizontal_tail),
            vertical_tail: surface(&spec.vertical_tail),
            stators: [&spec.stators.drag, &spec.stators.roll],
        }
    }
}

impl<C> CurveSet<C> {
    /// `f` of every curve, or `None` if `f` refuses one.
    pub(crate) fn map<D>(&self, f: impl Fn(&C) -> Option<D>) -> Option<CurveSet<D>> {
        let surface = |s: &SurfaceCurves<C>| -> Option<SurfaceCurves<D>> {
            Some(SurfaceCurves {
                lift: f(&s.lift)?,
                drag: f(&s.drag)?,
                moment: match &s.moment {
                    Some(m) => Some(f(m)?),
                    None => None,
                },
            })
        };
        let [l, d, m, y, r, n] = &self.wing_body;
        let [st_drag, st_roll] = &self.stators;
        Some(CurveSet {
            wing_body: [f(l)?, f(d)?, f(m)?, f(y)?, f(r)?, f(n)?],
            horizontal_tail: surface(&self.horizontal_tail)?,
            vertical_tail: surface(&self.vertical_tail)?,
            stators: [f(st_drag)?, f(st_roll)?],
        })
    }
}
