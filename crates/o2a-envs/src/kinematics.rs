//! Planar kinematics of a serial chain: forward kinematics of the manipulator
//! centre and damped least-squares inverse kinematics. Below both the world
//! (which places the arm) and the demonstrators (which plan with it), so
//! neither imports the other.

/// A planar serial chain: where it is based, its links and the fixed rotation
/// of each link relative to its parent; the manipulator centre lies
/// `tip_offset` beyond the end of the last link.
#[derive(Debug, Clone, Copy)]
pub struct Chain<'a> {
    pub base: [f64; 2],
    pub links: &'a [f64],
    pub offsets: &'a [f64],
    pub tip_offset: f64,
    /// Joint ranges the IK keeps to; `None` = unlimited.
    pub ranges: Option<&'a [[f64; 2]]>,
}

impl Chain<'_> {
    /// The manipulator centre at joint angles `q`.
    pub fn tip(&self, q: &[f64]) -> [f64; 2] {
        let mut a = 0.0;
        let mut p = self.base;
        for i in 0..self.links.len() {
            a += self.offsets[i] + q[i];
            let l = self.links[i]
                + if i + 1 == self.links.len() {
                    self.tip_offset
                } else {
                    0.0
                };
            p[0] += l * a.cos();
            p[1] += l * a.sin();
        }
        p
    }
}

/// Damped least-squares IK for the manipulator centre, from `q0`.
pub fn ik(arm: &Chain, target: [f64; 2], q0: &[f64]) -> Vec<f64> {
    ik_pose(arm, target, None, q0)
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting (the
/// damped systems of both IKs: the planar arms' 3x3 and the UR5's 6x6); a
/// vanishing pivot leaves its unknown at 0.
pub(crate) fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap_or(c);
        a.swap(c, p);
        b.swap(c, p);
        if a[c][c].abs() < 1e-300 {
            continue;
        }
        for r in c + 1..N {
            let f = a[r][c] / a[c][c];
            for k in c..N {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for c in (0..N).rev() {
        let s: f64 = (c + 1..N).map(|k| a[c][k] * x[k]).sum();
        x[c] = if a[c][c].abs() < 1e-300 {
            0.0
        } else {
            (b[c] - s) / a[c][c]
        };
    }
    x
}

/// Damped least-squares IK for the manipulator centre and, when `heading` is
/// given, the direction the hand points (rad, weighted 0.5 against metres).
pub fn ik_pose(arm: &Chain, target: [f64; 2], heading: Option<f64>, q0: &[f64]) -> Vec<f64> {
    ik_weighted(arm, target, heading, HEADING_WEIGHT, q0)
}

/// The scripted plans' weight of heading (rad) against position (m) in the IK.
pub const HEADING_WEIGHT: f64 = 0.5;

pub fn ik_weighted(
    arm: &Chain,
    target: [f64; 2],
    heading: Option<f64>,
    w: f64,
    q0: &[f64],
) -> Vec<f64> {
    let n = arm.links.len();
    let mut q = q0.to_vec();
    for _ in 0..300 {
        let p = arm.tip(&q);
        let end: f64 = arm.offsets.iter().zip(&q).map(|(o, a)| o + a).sum();
        let mut e = [target[0] - p[0], target[1] - p[1], 0.0];
        if let Some(h) = heading {
            let d = h - end;
            e[2] = w * d.sin().atan2(d.cos());
        }
        if (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt() < 1e-6 {
            break;
        }
        // Jacobian of the planar chain: position column i = z x (p - joint_i),
        // heading row = 1 per joint.
        let mut jac = vec![[0.0; 3]; n];
        let mut a = 0.0;
        let mut j = arm.base;
        for (i, col) in jac.iter_mut().enumerate() {
            a += arm.offsets[i] + q[i];
            *col = [
                -(p[1] - j[1]),
                p[0] - j[0],
                if heading.is_some() { w } else { 0.0 },
            ];
            j[0] += arm.links[i] * a.cos();
            j[1] += arm.links[i] * a.sin();
        }
        // dq = J^T (J J^T + l^2 I)^-1 e
        let lam2 = 0.01;
        let mut m = [[0.0; 3]; 3];
        for (r, row) in m.iter_mut().enumerate() {
            row[r] = lam2;
            for c in 0..3 {
                row[c] += jac.iter().map(|col| col[r] * col[c]).sum::<f64>();
            }
        }
        let y = solve(m, e);
        for (qi, c) in q.iter_mut().zip(&jac) {
            *qi += (c[0] * y[0] + c[1] * y[1] + c[2] * y[2]).clamp(-0.3, 0.3);
        }
        if let Some(r) = arm.ranges {
            for (qi, [lo, hi]) in q.iter_mut().zip(r) {
                *qi = qi.clamp(*lo, *hi);
            }
        }
    }
    q
}
