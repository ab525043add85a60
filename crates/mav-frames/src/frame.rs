//! The frame markers.

use core::fmt;

/// A coordinate frame (a zero-sized marker type).
pub trait Frame: Copy + Clone + fmt::Debug + PartialEq + 'static {
    /// The frame's name.
    const NAME: &'static str;
}

macro_rules! frame {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub struct $name;
        impl Frame for $name {
            const NAME: &'static str = stringify!($name);
        }
    };
}

frame!(
    /// North-east-down earth frame (flat earth).
    Ned
);
frame!(
    /// Body axes: x forward along the duct axis, y right, z down.
    Body
);
frame!(
    /// Stability axes: body axes rotated by alpha about y (x along the projection of the
    /// air-relative velocity on the body x-z plane).
    Stability
);
frame!(
    /// Wind axes: x along the air-relative velocity.
    Wind
);
