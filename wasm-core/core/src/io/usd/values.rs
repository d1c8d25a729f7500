//! Reading fields and attribute values of prims as plain numbers, tokens and
//! point arrays.

use super::*;

/// A prim's field, `None` when absent; an error when the file's data for it
/// cannot be decoded.
pub(super) fn field(
    data: &dyn AbstractData,
    path: &sdf::Path,
    name: &str,
) -> Result<Option<Value>, ReadError> {
    data.try_field(path, name)
        .map(|v| v.map(|v| v.into_owned()))
        .map_err(|e| ReadError::Invalid {
            what: format!("USD: {path}: field '{name}' cannot be read: {e}"),
        })
}

/// An attribute's value: its default, else its first time sample (the flag
/// says which).
pub(super) fn attr(
    data: &dyn AbstractData,
    prim: &sdf::Path,
    name: &str,
) -> Result<Option<(Value, bool)>, ReadError> {
    let Ok(p) = prim.append_property(name) else {
        return Ok(None);
    };
    if !data.has_spec(&p) {
        return Ok(None);
    }
    if let Some(v) = field(data, &p, FieldKey::Default.as_str())? {
        if !matches!(v, Value::ValueBlock | Value::None) {
            return Ok(Some((v, false)));
        }
    }
    Ok(match field(data, &p, FieldKey::TimeSamples.as_str())? {
        Some(Value::TimeSamples(s)) => s.into_iter().next().map(|(_, v)| (v, true)),
        _ => None,
    })
}

pub(super) fn token(v: &Value) -> Option<String> {
    match v {
        Value::Token(t) => Some(t.as_str().to_string()),
        Value::String(s) => Some(s.clone()),
        _ => None,
    }
}

pub(super) fn ints(v: Value) -> Option<Vec<i64>> {
    Some(match v {
        Value::IntVec(v) => v.into_iter().map(i64::from).collect(),
        Value::UintVec(v) => v.into_iter().map(i64::from).collect(),
        Value::Int64Vec(v) => v,
        _ => return None,
    })
}

pub(super) fn points3(v: Value) -> Option<Vec<DVec3>> {
    Some(match v {
        Value::Vec3fVec(v) => v
            .into_iter()
            .map(|p| DVec3::new(p.x as f64, p.y as f64, p.z as f64))
            .collect(),
        Value::Vec3dVec(v) => v.into_iter().map(|p| DVec3::new(p.x, p.y, p.z)).collect(),
        Value::Vec3hVec(v) => v
            .into_iter()
            .map(|p| DVec3::new(p.x.to_f64(), p.y.to_f64(), p.z.to_f64()))
            .collect(),
        _ => return None,
    })
}

pub(super) fn vec3(v: &Value) -> Option<DVec3> {
    match v {
        Value::Vec3f(p) => Some(DVec3::new(p.x as f64, p.y as f64, p.z as f64)),
        Value::Vec3d(p) => Some(DVec3::new(p.x, p.y, p.z)),
        Value::Vec3h(p) => Some(DVec3::new(p.x.to_f64(), p.y.to_f64(), p.z.to_f64())),
        _ => None,
    }
}

pub(super) fn scalar(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x as f64),
        Value::Double(x) => Some(*x),
        Value::Half(x) => Some(x.to_f64()),
        _ => None,
    }
}

/// A required int array attribute of a `schema` prim.
pub(super) fn int_array(
    data: &dyn AbstractData,
    path: &sdf::Path,
    name: &str,
    schema: &str,
) -> Result<Vec<i64>, ReadError> {
    attr(data, path, name)?
        .and_then(|(v, _)| ints(v))
        .ok_or_else(|| ReadError::Invalid {
            what: format!("{path}: {schema} without {name}"),
        })
}

/// Per-element counts must be non-negative and add up to the `items` there are.
pub(super) fn check_counts(
    path: &sdf::Path,
    name: &str,
    counts: &[i64],
    items: usize,
    what: &str,
) -> Result<(), ReadError> {
    let total: i64 = counts.iter().map(|&c| c.max(0)).sum();
    if counts.iter().any(|&c| c < 0) || total != items as i64 {
        return Err(ReadError::Invalid {
            what: format!("{path}: {name} add up to {total}, but there are {items} {what}"),
        });
    }
    Ok(())
}
