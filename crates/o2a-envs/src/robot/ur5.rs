//! The UR5's kinematics from its published Denavit–Hartenberg parameters:
//! forward kinematics, and the damped-least-squares inverse kinematics the
//! scripted motions use to turn tool positions into joint waypoints.
//!
//! Source of the parameters: Universal Robots, "DH parameters for
//! calculations of kinematics and dynamics" (UR support article, table
//! "UR5": d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
//! d5 = 0.09465, d6 = 0.0823 m; alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)), the
//! standard DH convention T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
//! The generated MJCF (`mjcf.rs`) nests its link bodies by the same
//! transforms, so MuJoCo's kinematics and [`forward`] agree (a test checks
//! it).

use std::f64::consts::FRAC_PI_2;

/// One row of a standard DH table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dh {
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
}

/// The UR5's DH table (Universal Robots' published values).
pub const UR5_DH: [Dh; 6] = [
    Dh {
        d: 0.089159,
        a: 0.0,
        alpha: FRAC_PI_2,
    },
    Dh {
        d: 0.0,
        a: -0.425,
        alpha: 0.0,
    },
    Dh {
        d: 0.0,
        a: -0.39225,
        alpha: 0.0,
    },
    Dh {
        d: 0.10915,
        a: 0.0,
        alpha: FRAC_PI_2,
    },
    Dh {
        d: 0.09465,
        a: 0.0,
        alpha: -FRAC_PI_2,
    },
    Dh {
        d: 0.0823,
        a: 0.0,
        alpha: 0.0,
    },
];

/// The UR5's joint limits (±2π on every joint, as the real arm); the
/// scripted motions and STO's candidates stay inside them.
pub const JOINT_LIMIT: f64 = 2.0 * std::f64::consts::PI;

type Mat4 = [[f64; 4]; 4];

fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// T = Rz(theta) Tz(d) Tx(a) Rx(alpha).
fn dh_transform(theta: f64, p: &Dh) -> Mat4 {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = p.alpha.sin_cos();
    [
        [ct, -st * ca, st * sa, p.a * ct],
        [st, ct * ca, -ct * sa, p.a * st],
        [0.0, sa, ca, p.d],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// The flange frame after joints `q` in the base frame, as a 4x4 transform.
pub fn flange(q: &[f64; 6]) -> Mat4 {
    let mut t: Mat4 = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for (qi, p) in q.iter().zip(&UR5_DH) {
        t = mul(&t, &dh_transform(*qi, p));
    }
    t
}

/// The tool point `tool` metres along the flange's z axis, in the base
/// frame, and the flange's z axis (the tool's direction).
pub fn forward(q: &[f64; 6], tool: f64) -> ([f64; 3], [f64; 3]) {
    let t = flange(q);
    let z = [t[0][2], t[1][2], t[2][2]];
    (
        [
            t[0][3] + tool * z[0],
            t[1][3] + tool * z[1],
            t[2][3] + tool * z[2],
        ],
        z,
    )
}

/// Joint angles that put the tool point at `target` (base frame) with the
/// tool pointing straight down and the flange's x axis along the base's x
/// (so a brush or hammer head lies across the base's y), starting from
/// `seed`: damped least squares on those six residuals with a
/// finite-difference Jacobian. Returns the solution and its residual
/// position error (m).
pub fn inverse(target: [f64; 3], seed: [f64; 6], tool: f64) -> ([f64; 6], f64) {
    const LAMBDA: f64 = 0.05;
    const AXIS_WEIGHT: f64 = 0.3;
    let residual = |q: &[f64; 6]| -> [f64; 6] {
        let t = flange(q);
        let z = [t[0][2], t[1][2], t[2][2]];
        [
            target[0] - (t[0][3] + tool * z[0]),
            target[1] - (t[1][3] + tool * z[1]),
            target[2] - (t[2][3] + tool * z[2]),
            AXIS_WEIGHT * -z[0],
            AXIS_WEIGHT * -z[1],
            AXIS_WEIGHT * -t[1][0],
        ]
    };
    let mut q = seed;
    for _ in 0..200 {
        let e = residual(&q);
        let err: f64 = e[..3].iter().map(|v| v * v).sum::<f64>().sqrt();
        let axis: f64 = e[3..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if err < 1e-6 && axis < 1e-6 {
            break;
        }
        // J[i][j] = d(-residual_i)/dq_j
        let mut jac = [[0.0; 6]; 6];
        let h = 1e-6;
        for j in 0..6 {
            let mut qp = q;
            qp[j] += h;
            let ep = residual(&qp);
            for i in 0..6 {
                jac[i][j] = (e[i] - ep[i]) / h;
            }
        }
        // dq = J^T (J J^T + lambda^2 I)^-1 e
        let mut jjt = [[0.0; 6]; 6];
        for i in 0..6 {
            for k in 0..6 {
                jjt[i][k] = (0..6).map(|j| jac[i][j] * jac[k][j]).sum();
            }
            jjt[i][i] += LAMBDA * LAMBDA;
        }
        let y = crate::kinematics::solve(jjt, e);
        for j in 0..6 {
            let dq: f64 = (0..6).map(|i| jac[i][j] * y[i]).sum();
            q[j] = (q[j] + dq).clamp(-JOINT_LIMIT, JOINT_LIMIT);
        }
    }
    let (p, _) = forward(&q, tool);
    let err =
        ((target[0] - p[0]).powi(2) + (target[1] - p[1]).powi(2) + (target[2] - p[2]).powi(2))
            .sqrt();
    (q, err)
}

/// The rotation about x by `alpha` as a MuJoCo quaternion (w, x, y, z).
pub fn quat_x(alpha: f64) -> [f64; 4] {
    let (s, c) = (alpha / 2.0).sin_cos();
    [c, s, 0.0, 0.0]
}
