//! The vehicle's physics as docs/model.md writes it down ("The scalar equations", "Force
//! elements", "Performance characteristics and outputs") and the README's table of outputs
//! describes them, typed in here term by term and never taken from src/model: the matrices of
//! ẋ = A x + B u, y = C x + D u, with states, inputs, outputs and parameters by their FMU names.
//! The tests of Model Exchange check the FMU's derivatives, Jacobians and ModelStructure
//! against it.

/// x, in docs/model.md's order.
pub const STATES: [&str; 8] = ["zv", "theta_v", "za", "theta_a", "zv_dot", "theta_v_dot", "za_dot", "theta_a_dot"];
/// u, in docs/model.md's order.
pub const INPUTS: [&str; 6] = ["z0l", "z0r", "dz0l", "dz0r", "Fa_l", "Fa_r"];
/// The time derivative of each state, as the FMU names it.
pub const DERIVATIVES: [&str; 8] =
    ["zv_dot", "theta_v_dot", "za_dot", "theta_a_dot", "zv_ddot", "theta_v_ddot", "za_ddot", "theta_a_ddot"];
/// The model's parameters (the FMU also has the initial state, `<state>_start`).
pub const PARAMETERS: [&str; 10] = ["m_v", "I_vx", "m_a", "I_ax", "k", "c", "k_t", "c_t", "d", "b"];
/// Every output of the FMU.
pub const OUTPUTS: [&str; 23] = [
    "zv",
    "zv_dot",
    "zv_ddot",
    "theta_v",
    "theta_v_dot",
    "theta_v_ddot",
    "za",
    "za_dot",
    "za_ddot",
    "theta_a",
    "theta_a_dot",
    "theta_a_ddot",
    "f1",
    "f2l",
    "f2r",
    "f3",
    "f4",
    "spring_defl_l",
    "spring_defl_r",
    "Fs_l",
    "Fs_r",
    "Ft_l",
    "Ft_r",
];

pub type Row = ([f64; 8], [f64; 6]);

/// One parameter set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physics {
    pub m_v: f64,
    pub i_vx: f64,
    pub m_a: f64,
    pub i_ax: f64,
    pub k: f64,
    pub c: f64,
    pub k_t: f64,
    pub c_t: f64,
    pub d: f64,
    pub b: f64,
}

/// An output: the row of [C | D] of a linear signal, or the magnitude of one (f1–f4).
#[derive(Clone, Copy, Debug)]
pub struct Output {
    pub row: Row,
    pub magnitude: bool,
}

pub fn state_index(name: &str) -> usize {
    STATES.iter().position(|s| *s == name).unwrap_or_else(|| panic!("{name} is not a state"))
}

impl Physics {
    /// docs/model.md, "Parameters": the study's values, d and b as chosen there.
    pub fn study() -> Self {
        Self::from_values([2125.0, 744.0, 232.0, 45.08, 55_000.0, 5_700.0, 200_000.0, 0.0, 0.47, 0.743])
    }

    /// From values in [`PARAMETERS`] order.
    pub fn from_values(v: [f64; 10]) -> Self {
        let [m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b] = v;
        Self { m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b }
    }

    /// In [`PARAMETERS`] order.
    pub fn values(&self) -> [f64; 10] {
        [self.m_v, self.i_vx, self.m_a, self.i_ax, self.k, self.c, self.k_t, self.c_t, self.d, self.b]
    }

    /// The four equations of motion, each divided by its mass or inertia: the rows of [A | B] for
    /// z̈_v, θ̈_v, z̈_a, θ̈_a. Columns: z_v, θ_v, z_a, θ_a, ż_v, θ̇_v, ż_a, θ̇_a | z_0l, z_0r, ż_0l, ż_0r,
    /// Fa_l, Fa_r.
    fn accelerations(&self) -> [Row; 4] {
        let Self { m_v, i_vx, m_a, i_ax, k, c, k_t, c_t, d, b } = *self;
        let (kd2, cd2, ktb2, ctb2) = (2.0 * k * d * d, 2.0 * c * d * d, 2.0 * k_t * b * b, 2.0 * c_t * b * b);
        let per = |row: Row, mass: f64| (row.0.map(|v| v / mass), row.1.map(|v| v / mass));
        [
            // m_v z̈_v = −2k (z_v − z_a) − 2c (ż_v − ż_a) + (Fa_l + Fa_r)
            per(([-2.0 * k, 0.0, 2.0 * k, 0.0, -2.0 * c, 0.0, 2.0 * c, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 1.0]), m_v),
            // I_vx θ̈_v = −2kd² (θ_v − θ_a) − 2cd² (θ̇_v − θ̇_a) + d (Fa_l − Fa_r)
            per(([0.0, -kd2, 0.0, kd2, 0.0, -cd2, 0.0, cd2], [0.0, 0.0, 0.0, 0.0, d, -d]), i_vx),
            // m_a z̈_a = 2k (z_v − z_a) + 2c (ż_v − ż_a) − 2k_t z_a − 2c_t ż_a
            //           + k_t (z_0l + z_0r) + c_t (ż_0l + ż_0r) − (Fa_l + Fa_r)
            per(
                (
                    [2.0 * k, 0.0, -2.0 * k - 2.0 * k_t, 0.0, 2.0 * c, 0.0, -2.0 * c - 2.0 * c_t, 0.0],
                    [k_t, k_t, c_t, c_t, -1.0, -1.0],
                ),
                m_a,
            ),
            // I_ax θ̈_a = 2kd² (θ_v − θ_a) + 2cd² (θ̇_v − θ̇_a) − 2k_t b² θ_a − 2c_t b² θ̇_a
            //            + k_t b (z_0l − z_0r) + c_t b (ż_0l − ż_0r) − d (Fa_l − Fa_r)
            per(
                (
                    [0.0, kd2, 0.0, -kd2 - ktb2, 0.0, cd2, 0.0, -cd2 - ctb2],
                    [k_t * b, -k_t * b, c_t * b, -c_t * b, -d, d],
                ),
                i_ax,
            ),
        ]
    }

    /// Row i of [A | B]: the time derivative of state i.
    pub fn derivative_row(&self, i: usize) -> Row {
        if i < 4 {
            // The positions' derivatives are the rates.
            let mut rate = [0.0; 8];
            rate[i + 4] = 1.0;
            (rate, [0.0; 6])
        } else {
            self.accelerations()[i - 4]
        }
    }

    pub fn a(&self) -> [[f64; 8]; 8] {
        std::array::from_fn(|i| self.derivative_row(i).0)
    }

    /// The output `name` (README, "The variables"; docs/model.md for f1–f4 and the forces).
    pub fn output(&self, name: &str) -> Output {
        let Self { k, c, k_t, c_t, d, b, .. } = *self;
        let unit = |i: usize| {
            let mut row = [0.0; 8];
            row[i] = 1.0;
            row
        };
        let signed = |row: Row| Output { row, magnitude: false };
        let magnitude = |row: Row| Output { row, magnitude: true };
        let [acc_zv, acc_theta_v, acc_za, acc_theta_a] = self.accelerations();
        let none = [0.0; 6];
        match name {
            "zv" | "theta_v" | "za" | "theta_a" | "zv_dot" | "theta_v_dot" | "za_dot" | "theta_a_dot" => {
                signed((unit(state_index(name)), none))
            }
            "zv_ddot" => signed(acc_zv),
            "theta_v_ddot" => signed(acc_theta_v),
            "za_ddot" => signed(acc_za),
            "theta_a_ddot" => signed(acc_theta_a),
            // f1 = |z̈_v|, f2l = |z_a − z_0l|, f2r = |z_a − z_0r|, f3 = |z_v − z_a|, f4 = |θ_v|
            "f1" => magnitude(acc_zv),
            "f2l" => magnitude((unit(2), [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0])),
            "f2r" => magnitude((unit(2), [0.0, -1.0, 0.0, 0.0, 0.0, 0.0])),
            "f3" => magnitude(([1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0], none)),
            "f4" => magnitude((unit(1), none)),
            // δ_l = z_v + dθ_v − z_a − dθ_a, δ_r = z_v − dθ_v − z_a + dθ_a
            "spring_defl_l" => signed(([1.0, d, -1.0, -d, 0.0, 0.0, 0.0, 0.0], none)),
            "spring_defl_r" => signed(([1.0, -d, -1.0, d, 0.0, 0.0, 0.0, 0.0], none)),
            // F_s = −k δ − c δ̇ + Fa
            "Fs_l" => signed(([-k, -k * d, k, k * d, -c, -c * d, c, c * d], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0])),
            "Fs_r" => signed(([-k, k * d, k, -k * d, -c, c * d, c, -c * d], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0])),
            // F_t,l = k_t (z_0l − z_a − bθ_a) + c_t (ż_0l − ż_a − bθ̇_a); right: the signs of b change
            "Ft_l" => signed(([0.0, 0.0, -k_t, -k_t * b, 0.0, 0.0, -c_t, -c_t * b], [k_t, 0.0, c_t, 0.0, 0.0, 0.0])),
            "Ft_r" => signed(([0.0, 0.0, -k_t, k_t * b, 0.0, 0.0, -c_t, c_t * b], [0.0, k_t, 0.0, c_t, 0.0, 0.0])),
            other => panic!("{other} is not an output of the vehicle"),
        }
    }
}

/// row · (x, u), and the sum of the magnitudes of its terms: the size of the numbers that cancel,
/// which a rounding error is relative to.
pub fn apply(row: &Row, x: &[f64; 8], u: &[f64; 6]) -> (f64, f64) {
    let terms = row.0.iter().zip(x).chain(row.1.iter().zip(u)).map(|(a, b)| a * b);
    terms.fold((0.0, 0.0), |(sum, size), term| (sum + term, size + term.abs()))
}

/// ẋ = A x + B u, with each component's size as in [`apply`].
pub fn derivatives(physics: &Physics, x: &[f64; 8], u: &[f64; 6]) -> [(f64, f64); 8] {
    std::array::from_fn(|i| apply(&physics.derivative_row(i), x, u))
}

/// The output's value at (x, u), and the size of its terms.
pub fn output_value(output: &Output, x: &[f64; 8], u: &[f64; 6]) -> (f64, f64) {
    let (value, size) = apply(&output.row, x, u);
    (if output.magnitude { value.abs() } else { value }, size)
}
