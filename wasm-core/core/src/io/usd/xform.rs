//! Transforms: a prim's `xformOp:*` stack as a matrix, and points taken to
//! world space.

use super::*;

/// The local transform of a prim from its `xformOpOrder`, and whether it
/// resets the parent's transform. Column-vector convention: the first op in
/// the order is the outermost.
pub(super) fn local_xform(
    data: &dyn AbstractData,
    prim: &sdf::Path,
    warnings: &mut Vec<String>,
) -> Result<(DMat4, bool), ReadError> {
    let Some((Value::TokenVec(order), _)) = attr(data, prim, "xformOpOrder")? else {
        return Ok((DMat4::IDENTITY, false));
    };
    let mut m = DMat4::IDENTITY;
    let mut reset = false;
    for op in order {
        let op = op.as_str();
        if op == "!resetXformStack!" {
            reset = true;
            m = DMat4::IDENTITY;
            continue;
        }
        let (invert, name) = match op.strip_prefix("!invert!") {
            Some(n) => (true, n),
            None => (false, op),
        };
        let Some((v, _)) = attr(data, prim, name)? else {
            warnings.push(format!("{prim}: xformOp '{name}' has no value; ignored"));
            continue;
        };
        let kind = name.strip_prefix("xformOp:").unwrap_or(name);
        let kind = kind.split(':').next().unwrap_or(kind);
        let deg = |x: f64| x.to_radians();
        let op_m = match kind {
            "translate" => vec3(&v).map(DMat4::from_translation),
            "scale" => vec3(&v).map(DMat4::from_scale),
            "rotateX" => scalar(&v).map(|a| DMat4::from_rotation_x(deg(a))),
            "rotateY" => scalar(&v).map(|a| DMat4::from_rotation_y(deg(a))),
            "rotateZ" => scalar(&v).map(|a| DMat4::from_rotation_z(deg(a))),
            "rotateXYZ" | "rotateXZY" | "rotateYXZ" | "rotateYZX" | "rotateZXY" | "rotateZYX" => {
                vec3(&v).map(|r| {
                    let axes = &kind[6..];
                    let mut rm = DMat4::IDENTITY;
                    // The first named axis is applied first (innermost).
                    for ax in axes.chars() {
                        let a = match ax {
                            'X' => DMat4::from_rotation_x(deg(r.x)),
                            'Y' => DMat4::from_rotation_y(deg(r.y)),
                            _ => DMat4::from_rotation_z(deg(r.z)),
                        };
                        rm = a * rm;
                    }
                    rm
                })
            }
            "orient" => match &v {
                Value::Quatf(q) => Some(DMat4::from_quat(
                    DQuat::from_xyzw(q.x as f64, q.y as f64, q.z as f64, q.w as f64).normalize(),
                )),
                Value::Quatd(q) => Some(DMat4::from_quat(
                    DQuat::from_xyzw(q.x, q.y, q.z, q.w).normalize(),
                )),
                _ => None,
            },
            // USD matrices are row-major for row vectors: as a flat array
            // they are the column-major form of the column-vector matrix.
            "transform" => match &v {
                Value::Matrix4d(mat) => Some(DMat4::from_cols_array(&mat.0)),
                _ => None,
            },
            _ => None,
        };
        match op_m {
            Some(om) => m *= if invert { om.inverse() } else { om },
            None => warnings.push(format!(
                "{prim}: xformOp '{name}' is not supported; ignored"
            )),
        }
    }
    Ok((m, reset))
}

pub(super) fn transform_points(
    world: &DMat4,
    pts: &[DVec3],
    path: &sdf::Path,
) -> Result<Vec<f32>, ReadError> {
    let mut out = Vec::with_capacity(3 * pts.len());
    for (i, p) in pts.iter().enumerate() {
        let q = world.transform_point3(*p);
        if !q.is_finite() {
            return Err(ReadError::NonFinite {
                what: format!("{path}: point {i}"),
            });
        }
        out.extend([q.x as f32, q.y as f32, q.z as f32]);
    }
    Ok(out)
}
