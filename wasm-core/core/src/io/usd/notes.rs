//! Review notes on `/Groom`: the app's JSON (a list of notes) as USD's own
//! metadata, `customData["tuftNotes"]`, a dictionary any USD tool reads
//! (`prim.GetCustomDataByKey("tuftNotes")`). JSON objects become
//! dictionaries, a list of objects a dictionary keyed `"0000"`, `"0001"`, …
//! in order, a list of numbers a `double[]`, strings, numbers and booleans
//! themselves. USD text quoting has no escapes that every reader agrees on,
//! so a note's text goes in as it is, never inside a JSON string.

use super::*;
use serde_json::{Map, Number, Value as Json};
use std::collections::HashMap;

/// The notes' JSON as a USD dictionary value; an error names what is not JSON.
pub(super) fn to_usd(json: &str) -> Result<Value, ReadError> {
    let v: Json = serde_json::from_str(json).map_err(|e| ReadError::Invalid {
        what: format!("review notes are not JSON: {e}"),
    })?;
    Ok(value(&v))
}

fn value(v: &Json) -> Value {
    match v {
        Json::Null => Value::String(String::new()),
        Json::Bool(b) => Value::Bool(*b),
        Json::Number(n) => Value::Double(n.as_f64().unwrap_or(0.0)),
        Json::String(s) => Value::String(s.clone()),
        Json::Array(a) if !a.is_empty() && a.iter().all(|x| x.is_number()) => {
            Value::DoubleVec(a.iter().filter_map(Json::as_f64).collect())
        }
        Json::Array(a) => Value::Dictionary(
            a.iter()
                .enumerate()
                .map(|(i, x)| (format!("{i:04}"), value(x)))
                .collect(),
        ),
        Json::Object(o) => {
            Value::Dictionary(o.iter().map(|(k, x)| (k.clone(), value(x))).collect())
        }
    }
}

/// The notes' JSON text back from the USD dictionary.
pub(super) fn from_usd(v: &Value) -> Option<String> {
    json(v).map(|j| j.to_string())
}

fn is_list(d: &HashMap<String, Value>) -> bool {
    let mut keys: Vec<&String> = d.keys().collect();
    keys.sort();
    keys.iter()
        .enumerate()
        .all(|(i, k)| **k == format!("{i:04}"))
}

fn json(v: &Value) -> Option<Json> {
    Some(match v {
        Value::Bool(b) => Json::Bool(*b),
        Value::Double(x) => number(*x),
        Value::Float(x) => number(*x as f64),
        Value::Int(i) => Json::Number((*i).into()),
        Value::Int64(i) => Json::Number((*i).into()),
        Value::String(s) => Json::String(s.clone()),
        Value::Token(t) => Json::String(t.as_str().to_string()),
        Value::DoubleVec(a) => Json::Array(a.iter().map(|&x| number(x)).collect()),
        Value::Dictionary(d) if is_list(d) => {
            let mut keys: Vec<&String> = d.keys().collect();
            keys.sort();
            Json::Array(keys.into_iter().filter_map(|k| json(&d[k])).collect())
        }
        Value::Dictionary(d) => {
            let mut m = Map::new();
            let mut keys: Vec<&String> = d.keys().collect();
            keys.sort();
            for k in keys {
                if let Some(x) = json(&d[k]) {
                    m.insert(k.clone(), x);
                }
            }
            Json::Object(m)
        }
        _ => return None,
    })
}

/// Whole numbers as integers (a frame of 12 reads back as 12, not 12.0).
fn number(x: f64) -> Json {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Json::Number((x as i64).into())
    } else {
        Number::from_f64(x).map_or(Json::Null, Json::Number)
    }
}
