//! AMD TressFX 2's ASCII `.tfx`: a `version 2.0` line, header lines
//! (`scale`, `rotation`, `translation`, `numStrands`, …), then per strand a
//! line `strand i numVerts n texcoord u v` followed by `n` lines of `x y z`.
//! `scale` and `translation` are applied; a non-zero `rotation` is not
//! (its convention is not written down) and is reported.

use super::strands::Strands;
use super::ReadError;
use crate::curves::CurveSet;

pub fn read(bytes: &[u8]) -> Result<(CurveSet, Vec<String>), ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|_| ReadError::Invalid {
        what: "TressFX 2 .tfx is not UTF-8 text".into(),
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let mut warnings = Vec::new();
    let (mut scale, mut translation) = (1.0f32, [0.0f32; 3]);
    let mut declared: Option<usize> = None;
    let num = |line: usize, tok: Option<&str>, what: &str| -> Result<f32, ReadError> {
        tok.and_then(|t| t.parse::<f32>().ok())
            .filter(|x| x.is_finite())
            .ok_or_else(|| ReadError::Syntax {
                line,
                message: format!("{what} needs a finite number"),
            })
    };
    match lines.next() {
        Some((_, l)) if l.starts_with("version") => {}
        other => {
            return Err(ReadError::BadMagic {
                format: "TressFX 2 .tfx",
                expected: "a 'version 2.0' line".into(),
                found: format!("{:?}", other.map(|(_, l)| l).unwrap_or("")),
            })
        }
    }
    let mut out = Strands::with_capacity(0, 0);
    let mut pts: Vec<f32> = Vec::new();
    let mut pending: Option<(usize, usize, usize)> = None; // (strand, verts left, line)
    let mut strands = 0usize;
    for (ln, line) in lines {
        let mut f = line.split_ascii_whitespace();
        let head = f.next().unwrap_or("");
        if let Some((s, left, _)) = pending.as_mut() {
            let x = num(ln, Some(head), "a point")?;
            let y = num(ln, f.next(), "a point")?;
            let z = num(ln, f.next(), "a point")?;
            pts.extend([
                x * scale + translation[0],
                y * scale + translation[1],
                z * scale + translation[2],
            ]);
            *left -= 1;
            if *left == 0 {
                let _ = s;
                out.push(&pts)?;
                pts.clear();
                pending = None;
            }
            continue;
        }
        match head {
            "scale" => scale = num(ln, f.next(), "scale")?,
            "translation" => {
                for t in translation.iter_mut() {
                    *t = num(ln, f.next(), "translation")?;
                }
            }
            "rotation" => {
                let r: Vec<f32> = (0..3)
                    .map(|_| num(ln, f.next(), "rotation"))
                    .collect::<Result<_, _>>()?;
                if r.iter().any(|&x| x != 0.0) {
                    warnings.push(format!(
                        "TressFX 2: rotation {r:?} (line {ln}) was not applied"
                    ));
                }
            }
            "numStrands" => {
                let n = num(ln, f.next(), "numStrands")?;
                if !(n >= 0.0 && n.fract() == 0.0) {
                    return Err(ReadError::Syntax {
                        line: ln,
                        message: format!("numStrands {n} is not a count"),
                    });
                }
                declared = Some(n as usize);
            }
            "strand" => {
                let idx = f.next();
                let rest: Vec<&str> = f.collect();
                let nv = rest
                    .iter()
                    .position(|&t| t == "numVerts")
                    .and_then(|i| rest.get(i + 1))
                    .and_then(|t| t.parse::<usize>().ok())
                    .ok_or_else(|| ReadError::Syntax {
                        line: ln,
                        message: format!("strand {} needs 'numVerts n'", idx.unwrap_or("?")),
                    })?;
                strands += 1;
                if nv == 0 {
                    out.push(&[])?;
                } else {
                    pending = Some((strands - 1, nv, ln));
                }
            }
            _ => {} // other header lines (bothEndsImmovable, maxNumVerticesInStrand, …)
        }
    }
    if let Some((s, left, line)) = pending {
        return Err(ReadError::Invalid {
            what: format!("TressFX 2 .tfx ends {left} point(s) short in strand {s} (line {line})"),
        });
    }
    if let Some(n) = declared {
        if n != strands {
            warnings.push(format!(
                "TressFX 2: numStrands says {n}, the file has {strands}"
            ));
        }
    }
    let (curves, mut w) = out.into_curves();
    w.extend(warnings);
    Ok((curves, w))
}
