//! The crate's error type.

/// Everything that can go wrong in `mav-aero`: invalid vehicle data, a curve evaluated outside
/// its range under [`OutOfRange::Error`](crate::OutOfRange::Error), non-finite inputs, TOML
/// problems. Every variant carries the offending numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AeroError {
    /// A value that must be finite is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// Dotted path of the field (`mass.mass_kg`, `mass.inertia.ixx_kgm2`,
        /// `aero.wing_body.cl.coefficients[1]`).
        field: String,
        /// The value found.
        value: f64,
    },
    /// A value that must be strictly positive is zero or negative.
    #[error("{field} must be positive, got {value}")]
    NonPositive {
        /// Dotted path of the field.
        field: String,
        /// The value found.
        value: f64,
    },
    /// The inertia tensor is not positive definite (`Ixx Izz > Ixz^2` fails).
    #[error(
        "{field}: inertia tensor is not positive definite: ixx = {ixx}, izz = {izz}, ixz = {ixz} (needs ixx*izz > ixz^2)"
    )]
    InertiaNotPositiveDefinite {
        /// Dotted path of the tensor (`mass.inertia`).
        field: String,
        /// Ixx, kg m^2.
        ixx: f64,
        /// Izz, kg m^2.
        izz: f64,
        /// Ixz, kg m^2.
        ixz: f64,
    },
    /// The principal moments of inertia break the triangle inequality (`I1 + I2 >= I3`),
    /// which no physical body can do.
    #[error(
        "{field}: principal moments of inertia {principal:?} break the triangle inequality: {largest} > {sum_of_others}"
    )]
    InertiaTriangleInequality {
        /// Dotted path of the tensor (`mass.inertia`).
        field: String,
        /// The three principal moments, kg m^2.
        principal: [f64; 3],
        /// The largest moment.
        largest: f64,
        /// The sum of the two others.
        sum_of_others: f64,
    },
    /// Table abscissae must increase strictly.
    #[error(
        "{field}: abscissae must increase strictly, but x[{index}] = {value} follows {previous}"
    )]
    NonIncreasingAbscissa {
        /// Dotted path of the table.
        field: String,
        /// Index of the offending abscissa.
        index: usize,
        /// The abscissa before it.
        previous: f64,
        /// The offending abscissa.
        value: f64,
    },
    /// Abscissae and ordinates of a table differ in length, or there are too few points.
    #[error(
        "{field}: a table needs at least 2 points and equal lengths, got x: {x_len}, y: {y_len}"
    )]
    TableShape {
        /// Dotted path of the table.
        field: String,
        /// Number of abscissae.
        x_len: usize,
        /// Number of ordinates.
        y_len: usize,
    },
    /// A polynomial has no coefficients, or a range whose bounds are not ordered.
    #[error("{field}: {reason}")]
    InvalidCurve {
        /// Dotted path of the curve.
        field: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// A curve whose policy is [`OutOfRange::Error`](crate::OutOfRange::Error) was evaluated
    /// outside its range.
    #[error("{quantity} = {value} is outside the model range [{lo}, {hi}]")]
    OutOfRange {
        /// Which model input (`alpha`, `beta`, `delta_ht`, ...).
        quantity: &'static str,
        /// The value asked for.
        value: f64,
        /// Lower end of the range.
        lo: f64,
        /// Upper end of the range.
        hi: f64,
    },
    /// An input of an evaluation is NaN or infinite (nothing was computed).
    #[error("aerodynamic input {quantity} must be finite, got {value}")]
    NonFiniteInput {
        /// Which input.
        quantity: &'static str,
        /// The value found.
        value: f64,
    },
    /// A least-squares fit is singular (too few distinct points for the requested powers).
    #[error("least-squares fit is singular: {points} points for {unknowns} unknowns")]
    SingularFit {
        /// Number of data points.
        points: usize,
        /// Number of coefficients asked for.
        unknowns: usize,
    },
    /// A least-squares fit asked for more than
    /// [`MAX_FIT_UNKNOWNS`](crate::MAX_FIT_UNKNOWNS) coefficients.
    #[error("least-squares fit of {unknowns} unknowns: more than the cap of {max}")]
    TooManyUnknowns {
        /// Number of coefficients asked for.
        unknowns: usize,
        /// The cap.
        max: usize,
    },
    /// The TOML text could not be parsed or does not have the expected shape (a syntax
    /// error, an unknown or missing key, a value of the wrong type).
    #[error("vehicle TOML: {message}")]
    Toml {
        /// The parser's message (it names the line and the key).
        message: String,
    },
    /// A value of a vehicle TOML that parsed but is invalid: the validation error, located at
    /// the key that holds the value (or, for an error about a whole table, such as an inertia
    /// tensor that is not positive definite, at the table's header).
    #[error("vehicle TOML line {line}, column {column} (`{key}`): {source}")]
    TomlValue {
        /// Line of the key, from 1.
        line: usize,
        /// Column of the key (or of the array element), from 1, in characters.
        column: usize,
        /// The dotted path that was located (`aero.wing_body.lift.coefficients[0]`).
        key: String,
        /// The validation error (its `field` is the same path, or the path below the table).
        source: Box<AeroError>,
    },
    /// A finite value outside its plausible range under
    /// [`PlausibilityPolicy::Error`](crate::PlausibilityPolicy::Error) (see
    /// [`Plausibility`](crate::Plausibility)).
    #[error("{0}")]
    Implausible(crate::Implausible),
    /// A mass or moment of inertia outside
    /// [`REPRESENTABLE_RANGE`](crate::REPRESENTABLE_RANGE), whatever the plausibility policy:
    /// the model's reciprocals and products of it would overflow or underflow.
    #[error(
        "{field} = {value:?} is outside [{lo:?}, {hi:?}], the range in which the model's products and reciprocals stay finite"
    )]
    Unrepresentable {
        /// Dotted path of the field.
        field: String,
        /// The value found.
        value: f64,
        /// Lower end of the representable range.
        lo: f64,
        /// Upper end of the representable range.
        hi: f64,
    },
    /// A blend width of [`PostStall`](crate::PostStall) that reaches a pole of the sphere
    /// (alpha = +-180 deg, beta = +-90 deg) from the envelope's edge.
    #[error("{field} = {value} reaches the pole from the fits' edge: it must be below {max}")]
    BlendTooWide {
        /// Dotted path of the width (`aero.post_stall.blend_alpha_rad`).
        field: String,
        /// The width found, rad.
        value: f64,
        /// The bound it must stay below, rad.
        max: f64,
    },
    /// A post-stall fits range (`aero.post_stall.fits_alpha_rad`) that does not contain the
    /// envelope's range: inside the envelope the fits act alone.
    #[error(
        "{field} = [{lo}, {hi}] must contain the envelope's range [{envelope_lo}, {envelope_hi}]"
    )]
    FitsRangeTooNarrow {
        /// Dotted path of the range.
        field: String,
        /// Its lower bound, rad.
        lo: f64,
        /// Its upper bound, rad.
        hi: f64,
        /// The envelope's lower bound, rad.
        envelope_lo: f64,
        /// The envelope's upper bound, rad.
        envelope_hi: f64,
    },
    /// A range of a [`Plausibility`](crate::Plausibility) with a NaN bound or `lo > hi`.
    #[error("{field} = [{lo:?}, {hi:?}] is not a range (needs lo <= hi and no NaN)")]
    InvalidRange {
        /// Which range (`plausibility.arm_m`).
        field: String,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
}
