//! Flying-qualities check against MIL-F-8785C (*Military Specification, Flying Qualities of
//! Piloted Airplanes*, 5 November 1980), Class I (small, light airplanes).
//!
//! ```text
//! Short-period damping zeta_sp (sec. 3.2.2.1.2, Table IV)
//!              Cat A and C          Cat B
//!   Level 1    0.35 <= z <= 1.30    0.30 <= z <= 2.00
//!   Level 2    0.25 <= z <= 2.00    0.20 <= z <= 2.00
//!   Level 3    0.15 <= z            0.15 <= z
//! Phugoid (sec. 3.2.1.2): Level 1 zeta >= 0.04, Level 2 zeta >= 0, Level 3 T_2 >= 55 s
//! Dutch roll minima (sec. 3.3.1.1, Table VI), Class I
//!              zeta    zeta*omega_n [rad/s]    omega_n [rad/s]
//!   L1 Cat A   0.19    0.35                    1.0
//!   L1 Cat B   0.08    0.15                    0.4
//!   L1 Cat C   0.08    0.15                    1.0
//!   L2 all     0.02    0.05                    0.4
//!   L3 all     0       -                       0.4
//! Roll-mode time constant maxima T_R [s] (sec. 3.3.1.2, Table VII), Class I
//!   Cat A, C: L1 1.0, L2 1.4, L3 10;  Cat B: L1 1.4, L2 3.0, L3 10
//! Spiral minimum time to double amplitude [s] (sec. 3.3.1.3, Table VIII), Class I
//!   Cat A: L1 12, L2 8, L3 4;  Cat B, C: L1 20, L2 8, L3 4   (a stable spiral passes)
//! ```

use crate::modes::{ModeKind, Modes};
use core::f64::consts::LN_2;

/// Flight-phase category of MIL-F-8785C sec. 1.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Non-terminal, rapid manoeuvring, precision tracking.
    A,
    /// Non-terminal, gradual manoeuvres.
    B,
    /// Terminal (take-off, approach, landing).
    C,
}

/// Flying-qualities level (1 best). `Beyond3` fails even Level 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// Level 1: clearly adequate.
    One,
    /// Level 2: adequate, some increase in workload.
    Two,
    /// Level 3: controllable.
    Three,
    /// Worse than Level 3.
    Beyond3,
}

/// One checked criterion.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// What is checked (`"short-period damping"`, ...).
    pub name: &'static str,
    /// Paragraph of MIL-F-8785C.
    pub paragraph: &'static str,
    /// The value checked.
    pub value: f64,
    /// Level achieved.
    pub level: Level,
}

/// The report of [`mil_f_8785c_class_i`]: one entry per criterion whose mode was found.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyingQualities {
    /// Category checked.
    pub category: Category,
    /// Criteria.
    pub criteria: Vec<Criterion>,
}

impl FlyingQualities {
    /// The worst level over all criteria (`None` if nothing was checked).
    pub fn overall(&self) -> Option<Level> {
        self.criteria.iter().map(|c| c.level).max()
    }
}

fn short_period_level(z: f64, cat: Category) -> Level {
    let (l1, l2) = match cat {
        Category::A | Category::C => ((0.35, 1.30), (0.25, 2.00)),
        Category::B => ((0.30, 2.00), (0.20, 2.00)),
    };
    if (l1.0..=l1.1).contains(&z) {
        Level::One
    } else if (l2.0..=l2.1).contains(&z) {
        Level::Two
    } else if z >= 0.15 {
        Level::Three
    } else {
        Level::Beyond3
    }
}

fn phugoid_level(zeta: f64, sigma: f64) -> Level {
    if zeta >= 0.04 {
        Level::One
    } else if zeta >= 0.0 {
        Level::Two
    } else if sigma <= 0.0 || LN_2 / sigma >= 55.0 {
        Level::Three
    } else {
        Level::Beyond3
    }
}

fn dutch_roll_level(zeta: f64, omega: f64, cat: Category) -> Level {
    let l1 = match cat {
        Category::A => (0.19, 0.35, 1.0),
        Category::B => (0.08, 0.15, 0.4),
        Category::C => (0.08, 0.15, 1.0),
    };
    let meets = |(z, zw, w): (f64, f64, f64)| zeta >= z && zeta * omega >= zw && omega >= w;
    if meets(l1) {
        Level::One
    } else if meets((0.02, 0.05, 0.4)) {
        Level::Two
    } else if zeta >= 0.0 && omega >= 0.4 {
        Level::Three
    } else {
        Level::Beyond3
    }
}

fn roll_level(t_r: f64, cat: Category) -> Level {
    let (l1, l2) = match cat {
        Category::A | Category::C => (1.0, 1.4),
        Category::B => (1.4, 3.0),
    };
    if t_r.is_nan() || t_r <= 0.0 {
        Level::Beyond3
    } else if t_r <= l1 {
        Level::One
    } else if t_r <= l2 {
        Level::Two
    } else if t_r <= 10.0 {
        Level::Three
    } else {
        Level::Beyond3
    }
}

fn spiral_level(t_double: Option<f64>, cat: Category) -> Level {
    let Some(t2) = t_double else {
        return Level::One;
    };
    let l1 = if cat == Category::A { 12.0 } else { 20.0 };
    if t2 >= l1 {
        Level::One
    } else if t2 >= 8.0 {
        Level::Two
    } else if t2 >= 4.0 {
        Level::Three
    } else {
        Level::Beyond3
    }
}

/// Checks longitudinal and/or lateral modes against MIL-F-8785C, Class I, one category.
/// Pass the modes you have (either may be `None`); a criterion whose mode is missing (e.g. an
/// aperiodic short period) is skipped.
pub fn mil_f_8785c_class_i(
    longitudinal: Option<&Modes>,
    lateral: Option<&Modes>,
    category: Category,
) -> FlyingQualities {
    let mut criteria = Vec::new();
    if let Some(lon) = longitudinal {
        if let Some(sp) = lon
            .get(ModeKind::ShortPeriod)
            .filter(|m| m.is_oscillatory())
        {
            let z = sp.damping_ratio();
            criteria.push(Criterion {
                name: "short-period damping ratio",
                paragraph: "3.2.2.1.2, Table IV",
                value: z,
                level: short_period_level(z, category),
            });
        }
        if let Some(ph) = lon.get(ModeKind::Phugoid).filter(|m| m.is_oscillatory()) {
            let z = ph.damping_ratio();
            criteria.push(Criterion {
                name: "phugoid damping ratio",
                paragraph: "3.2.1.2",
                value: z,
                level: phugoid_level(z, ph.eigenvalue.re),
            });
        }
    }
    if let Some(lat) = lateral {
        if let Some(dr) = lat.get(ModeKind::DutchRoll).filter(|m| m.is_oscillatory()) {
            let (z, w) = (dr.damping_ratio(), dr.natural_frequency());
            let level = dutch_roll_level(z, w, category);
            for (name, value) in [
                ("Dutch-roll damping ratio", z),
                ("Dutch-roll natural frequency", w),
                ("Dutch-roll zeta*omega_n", z * w),
            ] {
                criteria.push(Criterion {
                    name,
                    paragraph: "3.3.1.1, Table VI",
                    value,
                    level,
                });
            }
        }
        if let Some(roll) = lat.get(ModeKind::Roll) {
            let t = roll.time_constant();
            criteria.push(Criterion {
                name: "roll-mode time constant",
                paragraph: "3.3.1.2, Table VII",
                value: t,
                level: roll_level(t, category),
            });
        }
        if let Some(sp) = lat.get(ModeKind::Spiral) {
            let t2 = sp.time_to_double();
            criteria.push(Criterion {
                name: "spiral time to double amplitude",
                paragraph: "3.3.1.3, Table VIII",
                value: t2.unwrap_or(f64::INFINITY),
                level: spiral_level(t2, category),
            });
        }
    }
    FlyingQualities { category, criteria }
}

impl core::fmt::Display for Category {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Category::A => "A (rapid manoeuvring, precision tracking)",
            Category::B => "B (gradual manoeuvres)",
            Category::C => "C (take-off, approach, landing)",
        })
    }
}

impl core::fmt::Display for Level {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Level::One => "Level 1",
            Level::Two => "Level 2",
            Level::Three => "Level 3",
            Level::Beyond3 => "worse than Level 3",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the examples print: words, not `Debug`.
    #[test]
    fn analytic_categories_and_levels_print_in_words() {
        assert_eq!(Level::One.to_string(), "Level 1");
        assert_eq!(Level::Beyond3.to_string(), "worse than Level 3");
        assert_eq!(Category::C.to_string(), "C (take-off, approach, landing)");
    }

    // Boundaries re-declared from MIL-F-8785C Tables IV, VI, VII, VIII.
    #[test]
    fn val_mil_f_8785c_boundaries() {
        assert_eq!(short_period_level(0.35, Category::A), Level::One);
        assert_eq!(short_period_level(0.34, Category::A), Level::Two);
        assert_eq!(short_period_level(0.30, Category::B), Level::One);
        assert_eq!(short_period_level(0.24, Category::C), Level::Three);
        assert_eq!(short_period_level(0.10, Category::C), Level::Beyond3);
        assert_eq!(short_period_level(1.5, Category::A), Level::Two);
        assert_eq!(phugoid_level(0.05, -0.1), Level::One);
        assert_eq!(phugoid_level(0.01, -0.01), Level::Two);
        assert_eq!(phugoid_level(-0.01, LN_2 / 60.0), Level::Three);
        assert_eq!(phugoid_level(-0.1, LN_2 / 30.0), Level::Beyond3);
        assert_eq!(dutch_roll_level(0.19, 2.0, Category::A), Level::One);
        assert_eq!(dutch_roll_level(0.19, 1.5, Category::A), Level::Two); // zeta*omega 0.285 < 0.35
        assert_eq!(dutch_roll_level(0.10, 0.5, Category::B), Level::Two); // zeta*omega 0.05
        assert_eq!(dutch_roll_level(0.01, 0.5, Category::B), Level::Three);
        assert_eq!(roll_level(1.0, Category::A), Level::One);
        assert_eq!(roll_level(1.2, Category::B), Level::One);
        assert_eq!(roll_level(2.0, Category::C), Level::Three);
        assert_eq!(roll_level(11.0, Category::C), Level::Beyond3);
        assert_eq!(spiral_level(Some(15.0), Category::A), Level::One);
        assert_eq!(spiral_level(Some(15.0), Category::B), Level::Two);
        assert_eq!(spiral_level(Some(5.0), Category::C), Level::Three);
        assert_eq!(spiral_level(None, Category::C), Level::One);
    }
}
