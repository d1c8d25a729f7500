//! Emotes and shots in the Tuft USD convention (README):
//!
//! - `/Groom/Emotes` (a `Scope`, `visibility = invisible`, so renderers and
//!   DCCs that do not know Tuft do not draw the sculpts) holds one `Scope`
//!   per emote (`tuft:name`), and under it `<scope>/<layer>` `BasisCurves`
//!   with `tuft:role = "emote"`: the sculpted style-guide points of the set
//!   the emote was made on, with `tuft:layer` and `primvars:tuft:source`.
//! - `/Groom/Shots/<name>` (a `Scope`, `tuft:role = "shot"`) holds the shot's
//!   `tuft:startFrame`, `tuft:endFrame`, `tuft:mode`, `tuft:motion`, its
//!   on-demand set (`tuft:percent`, `tuft:seed`; absent: the rig's), and the
//!   keys as time samples: `tuft:weight:<emote>` (double, one sample per
//!   key, so any USD tool reads the weights with linear interpolation) and
//!   `tuft:ease` (token, `linear` or `smooth`: how a key goes to the next).

use openusd::sdf::{FieldKey, SpecType, Value};

use super::values::{attr, field, scalar, token};
use super::write::{identifier, LayerOut, Writer};
use super::*;
use crate::emote::{keyed_emotes, Ease, Key};
use crate::io::emotes::{mode_name, parse_mode, DocEmote, DocShot, Motion, SetChoice};
use crate::style_mover::Mode;

/// USD identifiers for `names`, made unique in order.
pub(super) fn unique_ids<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut used: Vec<String> = Vec::new();
    for n in names {
        let mut id = identifier(n);
        while used.contains(&id) {
            id.push('_');
        }
        used.push(id);
    }
    used
}

impl Writer {
    /// Time samples of an attribute with no default value.
    fn sampled(
        &mut self,
        prim: &sdf::Path,
        name: &str,
        type_name: &str,
        samples: sdf::TimeSampleMap,
    ) -> Result<(), ReadError> {
        let p = prim.append_property(name).map_err(usd_error)?;
        let spec = self.data.create_spec(p, SpecType::Attribute);
        spec.add(FieldKey::TypeName, Value::Token(type_name.into()));
        spec.add(FieldKey::Custom, Value::Bool(true));
        spec.add(FieldKey::TimeSamples, Value::TimeSamples(samples));
        Ok(())
    }

    /// `/Groom/Emotes` and `/Groom/Shots` (the caller lists them among
    /// `/Groom`'s children when the document has any).
    pub(super) fn emotes_and_shots(
        &mut self,
        groom: &sdf::Path,
        doc: &Document,
    ) -> Result<(), ReadError> {
        let ids = unique_ids(doc.emotes.iter().map(|e| e.name.as_str()));
        if !doc.emotes.is_empty() {
            let ep = groom.append_path("Emotes").map_err(usd_error)?;
            self.prim(&ep, "Scope", ids.clone(), vec!["visibility".into()]);
            self.attr(
                &ep,
                "visibility",
                "token",
                Value::Token("invisible".into()),
                false,
                false,
                None,
            )?;
            for (e, id) in doc.emotes.iter().zip(&ids) {
                self.emote(&ep.append_path(id.as_str()).map_err(usd_error)?, e)?;
            }
        }
        if !doc.shots.is_empty() {
            let sp = groom.append_path("Shots").map_err(usd_error)?;
            let shot_ids = unique_ids(doc.shots.iter().map(|s| s.name.as_str()));
            self.prim(&sp, "Scope", shot_ids.clone(), Vec::new());
            let emote_id = |n: &str| {
                doc.emotes
                    .iter()
                    .position(|e| e.name == n)
                    .map_or_else(|| identifier(n), |i| ids[i].clone())
            };
            for (s, id) in doc.shots.iter().zip(&shot_ids) {
                self.shot(
                    &sp.append_path(id.as_str()).map_err(usd_error)?,
                    s,
                    &emote_id,
                )?;
            }
        }
        Ok(())
    }

    fn emote(&mut self, p: &sdf::Path, e: &DocEmote) -> Result<(), ReadError> {
        let scopes: Vec<Scope> = Scope::ALL
            .into_iter()
            .filter(|s| e.layers.iter().any(|l| l.scope == *s))
            .collect();
        self.prim(
            p,
            "Scope",
            scopes.iter().map(|s| s.name().to_string()).collect(),
            vec!["tuft:name".into()],
        );
        self.attr(
            p,
            "tuft:name",
            "string",
            Value::String(e.name.clone()),
            true,
            false,
            None,
        )?;
        for s in scopes {
            let sp = p.append_path(s.name()).map_err(usd_error)?;
            let layers: Vec<&DocLayer> = e.layers.iter().filter(|l| l.scope == s).collect();
            let names = unique_ids(layers.iter().map(|l| l.name.as_str()));
            self.prim(&sp, "Scope", names.clone(), Vec::new());
            for (l, name) in layers.into_iter().zip(names) {
                let lp = sp.append_path(name.as_str()).map_err(usd_error)?;
                let out = LayerOut::of(l);
                let points = super::write::vec3f(l.curves.points());
                self.curves_prim(&lp, &out, "emote", points, &[])?;
            }
        }
        Ok(())
    }

    fn shot(
        &mut self,
        p: &sdf::Path,
        s: &DocShot,
        emote_id: &dyn Fn(&str) -> String,
    ) -> Result<(), ReadError> {
        let emotes = keyed_emotes(&s.keys);
        let mut props: Vec<String> = [
            "tuft:role",
            "tuft:name",
            "tuft:startFrame",
            "tuft:endFrame",
            "tuft:mode",
            "tuft:motion",
        ]
        .map(String::from)
        .to_vec();
        if s.set.is_some() {
            props.push("tuft:percent".into());
            props.push("tuft:seed".into());
        }
        if !s.picked.is_empty() {
            props.extend(
                [
                    "tuft:pickedLayers",
                    "tuft:pickedCounts",
                    "tuft:pickedGuides",
                ]
                .map(String::from),
            );
        }
        if !s.keys.is_empty() {
            props.push("tuft:ease".into());
        }
        let weight_names: Vec<String> = emotes
            .iter()
            .map(|n| format!("tuft:weight:{}", emote_id(n)))
            .collect();
        props.extend(weight_names.iter().cloned());
        self.prim(p, "Scope", Vec::new(), props);
        let string = |v: &str| Value::String(v.to_string());
        self.attr(p, "tuft:role", "string", string("shot"), true, false, None)?;
        self.attr(p, "tuft:name", "string", string(&s.name), true, false, None)?;
        let double = |x: f64| Value::Double(x);
        self.attr(
            p,
            "tuft:startFrame",
            "double",
            double(s.start),
            true,
            true,
            None,
        )?;
        self.attr(
            p,
            "tuft:endFrame",
            "double",
            double(s.end),
            true,
            true,
            None,
        )?;
        let token = |v: &str| Value::Token(v.into());
        self.attr(
            p,
            "tuft:mode",
            "token",
            token(mode_name(s.mode)),
            true,
            true,
            None,
        )?;
        self.attr(
            p,
            "tuft:motion",
            "token",
            token(s.motion.name()),
            true,
            true,
            None,
        )?;
        if let Some(c) = s.set {
            self.attr(
                p,
                "tuft:percent",
                "double",
                double(c.percent),
                true,
                true,
                None,
            )?;
            self.attr(
                p,
                "tuft:seed",
                "int64",
                Value::Int64(c.seed.min(i64::MAX as u64) as i64),
                true,
                true,
                None,
            )?;
        }
        if !s.picked.is_empty() {
            // Hand-picked style guides: the layers, how many each, and the sim guides in order.
            let names = s.picked.iter().map(|(l, _)| l.as_str().into()).collect();
            self.attr(
                p,
                "tuft:pickedLayers",
                "token[]",
                Value::TokenVec(names),
                true,
                true,
                None,
            )?;
            let counts = s.picked.iter().map(|(_, g)| g.len() as i32).collect();
            self.attr(
                p,
                "tuft:pickedCounts",
                "int[]",
                Value::IntVec(counts),
                true,
                true,
                None,
            )?;
            let guides = s
                .picked
                .iter()
                .flat_map(|(_, g)| g.iter().map(|&x| x as i32))
                .collect();
            self.attr(
                p,
                "tuft:pickedGuides",
                "int[]",
                Value::IntVec(guides),
                true,
                true,
                None,
            )?;
        }
        if !s.keys.is_empty() {
            let eases = s
                .keys
                .iter()
                .map(|k| (k.frame, token(k.ease.name())))
                .collect();
            self.sampled(p, "tuft:ease", "token", eases)?;
        }
        for (n, attr_name) in emotes.iter().zip(&weight_names) {
            let w = s
                .keys
                .iter()
                .map(|k| (k.frame, double(k.weight(n))))
                .collect();
            self.sampled(p, attr_name, "double", w)?;
        }
        Ok(())
    }
}

/// An attribute's time samples (`None` when it has none).
fn samples_of(
    data: &dyn AbstractData,
    prim: &sdf::Path,
    name: &str,
) -> Result<Option<sdf::TimeSampleMap>, ReadError> {
    let Ok(p) = prim.append_property(name) else {
        return Ok(None);
    };
    if !data.has_spec(&p) {
        return Ok(None);
    }
    Ok(match field(data, &p, FieldKey::TimeSamples.as_str())? {
        Some(Value::TimeSamples(s)) => Some(s),
        _ => None,
    })
}

/// What [`read`](super::read) gathers of emotes and shots while it walks the prims.
#[derive(Default)]
pub(super) struct Gathered {
    /// Emote prim path → its layers, in the order first met.
    emotes: Vec<(String, Vec<DocLayer>)>,
    /// Shots, with their weights still under the emotes' prim names.
    shots: Vec<DocShot>,
}

impl Gathered {
    /// An emote's curves prim at `path`, read as a style layer.
    pub(super) fn emote_layer(&mut self, path: &sdf::Path, layer: DocLayer) {
        let s = path.as_str();
        let parts: Vec<&str> = s.split('/').collect();
        // The emote is the prim under `Emotes`; curves elsewhere count
        // under their grandparent (the `<emote>/<scope>/<layer>` shape).
        let emote = match parts.iter().position(|&c| c == "Emotes") {
            Some(i) if i + 1 < parts.len() - 1 => parts[..=i + 1].join("/"),
            _ => parts[..parts.len().saturating_sub(2).max(1)].join("/"),
        };
        match self.emotes.iter_mut().find(|(p, _)| *p == emote) {
            Some((_, layers)) => layers.push(layer),
            None => self.emotes.push((emote, vec![layer])),
        }
    }

    /// A prim marked `tuft:role = "shot"`.
    pub(super) fn shot(
        &mut self,
        data: &dyn AbstractData,
        path: &sdf::Path,
        warnings: &mut Vec<String>,
    ) -> Result<(), ReadError> {
        let text = |name: &str| -> Result<Option<String>, ReadError> {
            Ok(attr(data, path, name)?.and_then(|(v, _)| token(&v)))
        };
        let number = |name: &str| -> Result<Option<f64>, ReadError> {
            Ok(attr(data, path, name)?.and_then(|(v, _)| match v {
                Value::Int(i) => Some(i as f64),
                Value::Int64(i) => Some(i as f64),
                v => scalar(&v),
            }))
        };
        let name =
            text("tuft:name")?.unwrap_or_else(|| path.name().unwrap_or_default().to_string());
        let (Some(start), Some(end)) = (number("tuft:startFrame")?, number("tuft:endFrame")?)
        else {
            warnings.push(format!(
                "{path}: a shot without tuft:startFrame and tuft:endFrame; skipped"
            ));
            return Ok(());
        };
        let mode = match text("tuft:mode")? {
            None => Mode::Pre,
            Some(m) => parse_mode(&m).unwrap_or_else(|| {
                warnings.push(format!(
                    "{path}: tuft:mode '{m}' is not pre or post; read as pre"
                ));
                Mode::Pre
            }),
        };
        let motion = match text("tuft:motion")? {
            None => Motion::None,
            Some(m) => Motion::parse(&m).unwrap_or_else(|| {
                warnings.push(format!(
                    "{path}: tuft:motion '{m}' is not none, file or a demo motion (head-turn, nod, shake, jump, still); read as none"
                ));
                Motion::None
            }),
        };
        let set = match number("tuft:percent")? {
            Some(percent) => Some(SetChoice {
                percent,
                seed: number("tuft:seed")?.unwrap_or(1.0).max(0.0) as u64,
            }),
            None => None,
        };
        let picked = {
            let layers: Vec<String> = match attr(data, path, "tuft:pickedLayers")? {
                Some((Value::TokenVec(v), _)) => v.iter().map(|t| t.as_str().to_string()).collect(),
                _ => Vec::new(),
            };
            let counts = attr(data, path, "tuft:pickedCounts")?
                .and_then(|(v, _)| ints(v))
                .unwrap_or_default();
            let guides = attr(data, path, "tuft:pickedGuides")?
                .and_then(|(v, _)| ints(v))
                .unwrap_or_default();
            let total: i64 = counts.iter().sum();
            if layers.len() != counts.len()
                || counts.iter().any(|&c| c < 0)
                || total != guides.len() as i64
                || guides.iter().any(|&g| g < 0 || g > u32::MAX as i64)
            {
                if !layers.is_empty() {
                    warnings.push(format!(
                        "{path}: its hand-picked style guides do not add up ({} layers, {} counts, {} guides); read as none",
                        layers.len(),
                        counts.len(),
                        guides.len()
                    ));
                }
                Vec::new()
            } else {
                let mut at = 0usize;
                layers
                    .into_iter()
                    .zip(counts)
                    .map(|(l, c)| {
                        let g: Vec<u32> = guides[at..at + c as usize]
                            .iter()
                            .map(|&x| x as u32)
                            .collect();
                        at += c as usize;
                        (l, g)
                    })
                    .collect()
            }
        };
        // Every `tuft:weight:<emote>` attribute, and the key frames they and
        // `tuft:ease` sample.
        let props = match field(data, path, ChildrenKey::PropertyChildren.as_str())? {
            Some(Value::TokenVec(v)) => v.iter().map(|t| t.as_str().to_string()).collect(),
            _ => Vec::new(),
        };
        let mut channels: Vec<(String, sdf::TimeSampleMap)> = Vec::new();
        for p in props {
            if let Some(id) = p.strip_prefix("tuft:weight:") {
                if let Some(s) = samples_of(data, path, &p)? {
                    channels.push((id.to_string(), s));
                }
            }
        }
        let eases = samples_of(data, path, "tuft:ease")?.unwrap_or_default();
        let mut frames: Vec<f64> = channels
            .iter()
            .flat_map(|(_, s)| s.iter().map(|(t, _)| *t))
            .chain(eases.iter().map(|(t, _)| *t))
            .filter(|t| t.is_finite())
            .collect();
        frames.sort_by(f64::total_cmp);
        frames.dedup();
        let keys = frames
            .iter()
            .map(|&f| Key {
                frame: f,
                weights: channels
                    .iter()
                    .map(|(id, s)| (id.clone(), linear_at(s, f)))
                    .collect(),
                ease: eases
                    .iter()
                    .find(|(t, _)| *t == f)
                    .and_then(|(_, v)| token(v))
                    .and_then(|e| Ease::parse(&e))
                    .unwrap_or_default(),
            })
            .collect();
        self.shots.push(DocShot {
            name,
            start: start.min(end),
            end: end.max(start),
            set,
            picked,
            mode,
            motion,
            keys,
        });
        Ok(())
    }

    /// The emotes (named by their `tuft:name`, else their prim's name) and
    /// the shots with their weights renamed from prim names to emote names.
    pub(super) fn finish(
        self,
        data: &dyn AbstractData,
        warnings: &mut Vec<String>,
    ) -> Result<(Vec<DocEmote>, Vec<DocShot>), ReadError> {
        let mut emotes = Vec::with_capacity(self.emotes.len());
        let mut ids = Vec::with_capacity(self.emotes.len());
        for (path, layers) in self.emotes {
            let id = path.rsplit('/').next().unwrap_or_default().to_string();
            let name = match sdf::path(&path) {
                Ok(p) => attr(data, &p, "tuft:name")?.and_then(|(v, _)| token(&v)),
                Err(_) => None,
            }
            .unwrap_or_else(|| id.clone());
            ids.push(id);
            emotes.push(DocEmote { name, layers });
        }
        let mut shots = self.shots;
        for s in &mut shots {
            for k in &mut s.keys {
                for (n, _) in &mut k.weights {
                    match ids.iter().position(|i| i == n) {
                        Some(i) => *n = emotes[i].name.clone(),
                        None => {
                            let w = format!(
                                "shot '{}' keys emote '{n}', which the file does not have",
                                s.name
                            );
                            if !warnings.contains(&w) {
                                warnings.push(w);
                            }
                        }
                    }
                }
            }
        }
        Ok((emotes, shots))
    }
}

/// A double channel at `t` as USD evaluates it: linear between samples,
/// held outside them.
fn linear_at(s: &sdf::TimeSampleMap, t: f64) -> f64 {
    let mut v: Vec<(f64, f64)> = s
        .iter()
        .filter_map(|(t, v)| scalar(v).map(|x| (*t, x)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let Some(&(t0, v0)) = v.first() else {
        return 0.0;
    };
    if t <= t0 {
        return v0;
    }
    for w in v.windows(2) {
        let ((a, va), (b, vb)) = (w[0], w[1]);
        if t == a {
            return va;
        }
        if t < b {
            return va + (vb - va) * (t - a) / (b - a);
        }
    }
    v[v.len() - 1].1
}
