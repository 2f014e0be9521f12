//! Builds the default model: one state-space realisation of all on-axis transfer functions.

use super::{HelicopterModel, OnAxisTransferFunctions, OUTPUT_NAMES};
use crate::lti::{canonical_output_row, LtiError, Polynomial, StateSpace, TransferFunction};
use nalgebra::DMatrix;

/// One input's block: a shared denominator in controllable canonical form, and the outputs it
/// drives as numerators over that denominator.
struct Block {
    prefix: &'static str,
    input: usize,
    den: Polynomial,
    outputs: Vec<(&'static str, Polynomial)>,
    /// Optional position state integrating one of the outputs (named state, output name).
    integrator: Option<(&'static str, &'static str)>,
}

/// A cyclic axis (δp longitudinal, δr lateral): the attitude and its rate, the velocity and its
/// derivative (the acceleration), and the position integrating the velocity.
struct CyclicAxis<'a> {
    prefix: &'static str,
    input: usize,
    /// Attitude name, rate name, attitude transfer function (its denominator is the block's).
    attitude: (&'static str, &'static str, &'a TransferFunction),
    /// Velocity name, acceleration name, velocity numerator over that denominator.
    velocity: (&'static str, &'static str, Polynomial),
    /// Position state, ẋ = velocity.
    position: &'static str,
}

impl CyclicAxis<'_> {
    /// The block, `s` the Laplace variable as a polynomial.
    fn block(self, s: &Polynomial) -> Block {
        let (attitude, rate, tf) = self.attitude;
        let (velocity, acceleration, v) = self.velocity;
        let angle = tf.num().clone();
        Block {
            prefix: self.prefix,
            input: self.input,
            den: tf.den().clone(),
            outputs: vec![
                (attitude, angle.clone()),
                (rate, s * &angle),
                (velocity, v.clone()),
                (acceleration, s * &v),
            ],
            integrator: Some((self.position, velocity)),
        }
    }
}

/// The realisation of the on-axis transfer functions `tfs` (normally the defaults):
/// - δp → θ (24), q = sθ, u = (22)·(24), ax = su, plus a state x with ẋ = u;
/// - δr → φ, p = sφ, v, ay = sv (the lateral stand-in), plus a state y with ẏ = v;
/// - δψ → ψ (20), r = sψ;
/// - δc → h (17), w = −sh, az = −s²h (z down).
///
/// Each block is in controllable canonical form (`<axis>_xi<k>` = k-th derivative of the
/// block's internal variable), so the realisation is minimal per input and block-diagonal.
pub fn on_axis_realisation(tfs: &OnAxisTransferFunctions) -> Result<HelicopterModel, LtiError> {
    let s = Polynomial::new(vec![1.0, 0.0]);
    let psi = tfs.heading_from_pedals.num().clone();
    let h = tfs.height_from_collective.num().clone();
    let blocks = [
        CyclicAxis {
            prefix: "lon",
            input: 1,
            attitude: ("theta", "q", &tfs.pitch_from_cyclic),
            velocity: ("u", "ax", tfs.forward_velocity_from_cyclic().num().clone()),
            position: "x",
        }
        .block(&s),
        CyclicAxis {
            prefix: "lat",
            input: 0,
            attitude: ("phi", "p", &tfs.roll_from_cyclic),
            velocity: ("v", "ay", tfs.lateral_velocity_from_cyclic().num().clone()),
            position: "y",
        }
        .block(&s),
        Block {
            prefix: "yaw",
            input: 2,
            den: tfs.heading_from_pedals.den().clone(),
            outputs: vec![("psi", psi.clone()), ("r", &s * &psi)],
            integrator: None,
        },
        Block {
            prefix: "heave",
            input: 3,
            den: tfs.height_from_collective.den().clone(),
            outputs: vec![
                ("h", h.clone()),
                ("w", -&(&s * &h)),
                ("az", -&(&(&s * &s) * &h)),
            ],
            integrator: None,
        },
    ];
    let n: usize = blocks
        .iter()
        .map(|b| b.den.degree() + usize::from(b.integrator.is_some()))
        .sum();
    let (n_in, n_out) = (4, OUTPUT_NAMES.len());
    let mut a = DMatrix::zeros(n, n);
    let mut bm = DMatrix::zeros(n, n_in);
    let mut c = DMatrix::zeros(n_out, n);
    let mut d = DMatrix::zeros(n_out, n_in);
    let mut names = Vec::with_capacity(n);
    let row_of = |name: &str| OUTPUT_NAMES.iter().position(|o| *o == name);
    let mut offset = 0;
    for block in &blocks {
        let k = block.den.degree();
        let lead = block.den.leading();
        for i in 0..k {
            names.push(format!("{}_xi{}", block.prefix, i));
            if i + 1 < k {
                a[(offset + i, offset + i + 1)] = 1.0;
            }
            // `+ 0.0` turns −0.0 into 0.0 (tidy fixture text).
            a[(offset + k - 1, offset + i)] = -block.den.coefficient(i) / lead + 0.0;
        }
        bm[(offset + k - 1, block.input)] = 1.0;
        for (name, num) in &block.outputs {
            let (row, dd) = canonical_output_row(num, &block.den)?;
            let r = row_of(name).ok_or(LtiError::InvalidParameter {
                name: "output",
                reason: format!("unknown output {name}"),
            })?;
            for (i, v) in row.iter().enumerate() {
                c[(r, offset + i)] = *v;
            }
            d[(r, block.input)] = dd;
        }
        if let Some((state, of)) = block.integrator {
            let (row, dd) = block
                .outputs
                .iter()
                .find(|(name, _)| *name == of)
                .map(|(_, num)| canonical_output_row(num, &block.den))
                .ok_or(LtiError::InvalidParameter {
                    name: "integrator",
                    reason: format!("integrates unknown output {of}"),
                })??;
            let x = offset + k;
            names.push(state.to_string());
            for (i, v) in row.iter().enumerate() {
                a[(x, offset + i)] = *v;
            }
            bm[(x, block.input)] = dd;
            let r = row_of(state).ok_or(LtiError::InvalidParameter {
                name: "output",
                reason: format!("unknown output {state}"),
            })?;
            c[(r, x)] = 1.0;
        }
        offset += k + usize::from(block.integrator.is_some());
    }
    Ok(HelicopterModel::from_parts(
        "R44 hover, on-axis".to_string(),
        "Realises the on-axis transfer functions (17), (20), (22)+(24) of Drop et al. and the \
         lateral stand-in of DESIGN.md section 4 (controllable canonical blocks per input; \
         x, y integrate u, v; h up, w and az down)."
            .to_string(),
        names,
        StateSpace::new(a, bm, c, d)?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::helicopter::{default_model, INPUT_NAMES};
    use crate::lti::{Complex, TransferFunction};

    fn output(name: &str) -> usize {
        OUTPUT_NAMES.iter().position(|o| *o == name).unwrap()
    }
    fn input(name: &str) -> usize {
        INPUT_NAMES.iter().position(|o| *o == name).unwrap()
    }

    #[test]
    fn committed_fixture_equals_the_realisation() {
        // The fixture file must still be what on_axis_realisation builds (regenerate it if not).
        let built = on_axis_realisation(&OnAxisTransferFunctions::default()).unwrap();
        let file = default_model().unwrap();
        assert_eq!(built.state_names(), file.state_names());
        let (a, b) = (built.system(), file.system());
        for (x, y) in [
            (a.a(), b.a()),
            (a.b(), b.b()),
            (a.c(), b.c()),
            (a.d(), b.d()),
        ] {
            assert!((x - y).amax() < 1e-12);
        }
    }

    #[test]
    fn every_channel_matches_its_transfer_function() {
        // Each on-axis output must equal the paper's TF (and its derivatives) at any s, and every
        // off-axis entry must be zero.
        let tfs = OnAxisTransferFunctions::default();
        let m = default_model().unwrap();
        let s_poly =
            TransferFunction::new(Polynomial::new(vec![1.0, 0.0]), Polynomial::constant(1.0))
                .unwrap();
        let d = |tf: &TransferFunction| tf.series(&s_poly);
        let neg = |tf: &TransferFunction| tf.series(&TransferFunction::gain(-1.0));
        let int = |tf: &TransferFunction| {
            tf.series(
                &TransferFunction::new(Polynomial::constant(1.0), Polynomial::new(vec![1.0, 0.0]))
                    .unwrap(),
            )
        };
        let u = tfs.forward_velocity_from_cyclic();
        let v = tfs.lateral_velocity_from_cyclic();
        let h = &tfs.height_from_collective;
        let expected: Vec<(&str, &str, TransferFunction)> = vec![
            ("delta_p", "theta", tfs.pitch_from_cyclic.clone()),
            ("delta_p", "q", d(&tfs.pitch_from_cyclic)),
            ("delta_p", "u", u.clone()),
            ("delta_p", "ax", d(&u)),
            ("delta_p", "x", int(&u)),
            ("delta_r", "phi", tfs.roll_from_cyclic.clone()),
            ("delta_r", "p", d(&tfs.roll_from_cyclic)),
            ("delta_r", "v", v.clone()),
            ("delta_r", "ay", d(&v)),
            ("delta_r", "y", int(&v)),
            ("delta_psi", "psi", tfs.heading_from_pedals.clone()),
            ("delta_psi", "r", d(&tfs.heading_from_pedals)),
            ("delta_c", "h", h.clone()),
            ("delta_c", "w", neg(&d(h))),
            ("delta_c", "az", neg(&d(&d(h)))),
        ];
        for s in [
            Complex::new(0.1, 0.7),
            Complex::new(-2.0, 5.0),
            Complex::new(0.0, 30.0),
        ] {
            let g = m.system().eval(s).unwrap();
            for i in 0..4 {
                for o in 0..OUTPUT_NAMES.len() {
                    let want = expected
                        .iter()
                        .find(|(a, b, _)| input(a) == i && output(b) == o)
                        .map_or(Complex::new(0.0, 0.0), |(_, _, tf)| tf.eval(s));
                    let got = g[(o, i)];
                    assert!(
                        (got - want).norm() <= 1e-10 * (1.0 + want.norm()),
                        "{} → {} at {s}: {got} vs {want}",
                        INPUT_NAMES[i],
                        OUTPUT_NAMES[o]
                    );
                }
            }
        }
    }

    #[test]
    fn dc_gains_and_poles_match_the_transfer_functions() {
        let m = default_model().unwrap();
        // The integrator states of other channels make A singular, so evaluate at s = 1e-8
        // (relative error ≈ 1e-8 / slowest pole ≈ 3e-8 for these channels).
        let dc = |inp: &str, out: &str| {
            m.system().eval(Complex::new(1e-8, 0.0)).unwrap()[(output(out), input(inp))].re
        };
        // Analytic DC gains from the printed TFs (poles at the origin excluded):
        // θ/δp = 3.4·0.25/(38·(−0.5)·0.64); u/δp = 2.448·(−13.69)/(38·(−0.5)·0.64);
        // φ/δr = 13·0.25/(38·(−0.5)·3.2); r/δψ = 0.31/1.1; w/δc = −0.75·6.7/(0.34·9.5).
        let cases = [
            ("delta_p", "theta", 3.4 * 0.25 / (38.0 * -0.5 * 0.64)),
            ("delta_p", "u", 2.448 * -13.69 / (38.0 * -0.5 * 0.64)),
            ("delta_r", "phi", 13.0 * 0.25 / (38.0 * -0.5 * 3.2)),
            ("delta_psi", "r", 0.31 / 1.1),
            ("delta_c", "w", -0.75 * 6.7 / (0.34 * 9.5)),
        ];
        for (i, o, want) in cases {
            let got = dc(i, o);
            assert!(
                (got - want).abs() < 1e-6 * want.abs(),
                "{i}→{o}: {got} vs {want}"
            );
        }
        // Poles: the union of the TF denominators' roots plus the x and y integrators.
        let mut poles: Vec<Complex> = m.system().poles().unwrap();
        let root = |z: f64| Complex::new(z, 0.0);
        let pair = |re: f64, w2: f64| {
            let im = (w2 - re * re).sqrt();
            [Complex::new(re, im), Complex::new(re, -im)]
        };
        let mut expected = vec![
            root(-38.0),
            root(0.5),
            root(0.0),
            root(-38.0),
            root(0.5),
            root(0.0),
        ];
        expected.extend(pair(-0.55, 0.64));
        expected.extend(pair(-1.25, 3.2));
        expected.extend([root(0.0), root(-1.1), root(0.0), root(-0.34), root(-9.5)]);
        let key = |a: &Complex, b: &Complex| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
        poles.sort_by(key);
        expected.sort_by(key);
        assert_eq!(poles.len(), expected.len());
        for (p, e) in poles.iter().zip(&expected) {
            assert!((p - e).norm() < 1e-6, "{p} vs {e}");
        }
    }
}
