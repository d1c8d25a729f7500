//! Emotes and shots as a document holds them, and the command line's
//! operations on them: add and remove an emote, blend emotes onto the sim
//! guides, add a shot, key it, and play it into time samples.
//!
//! The numerics (the log-space blend, the keys' interpolation) are in
//! [`crate::emote`]; an emote made on one style-guide set is carried to
//! another by evaluating its mover field at the other set's roots
//! ([`carry`]).

//!
//! Files: this one (the types, and edits of emotes and shots), `play`
//! (carrying emotes between style-guide sets, blending them onto the sim
//! guides, playing a shot).

use super::document::{DocLayer, Document};
use super::ReadError;
use crate::curves::CurveSet;
use crate::emote::{insert_key, Ease, Key};
use crate::groom::Role;
use crate::sim::motion::MotionKind;
use crate::style_mover::Mode;

mod play;
pub use play::{carry, carry_layer, move_shot, move_with_emotes, nested, nested_layer};

/// A named sculpt: the sculpted points of the style guides of the set it
/// was made on, one style layer (with `sim_layer` and `source`) per sim
/// layer it changes.
#[derive(Clone, Debug, PartialEq)]
pub struct DocEmote {
    pub name: String,
    pub layers: Vec<DocLayer>,
}

impl DocEmote {
    /// The sim layers it sculpts, in its order.
    pub fn sim_layers(&self) -> Vec<String> {
        self.layers.iter().map(|l| l.sim_layer_name()).collect()
    }
    /// How many style guides it holds.
    pub fn style_guides(&self) -> usize {
        self.layers.iter().map(|l| l.curves.len()).sum()
    }
}

/// What moves underneath a shot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Motion {
    /// Nothing: the groom stands still and only the weights animate.
    #[default]
    None,
    /// One of the app's demo head motions, which Tuft's solver simulates.
    Demo(MotionKind),
    /// The file's own time samples (a simulation or animation cache).
    File,
}

impl Motion {
    /// The name in files and in the app: `none`, `file`, or the demo
    /// motion's (`head-turn`, `nod`, …).
    pub fn name(self) -> &'static str {
        match self {
            Motion::None => "none",
            Motion::Demo(k) => k.name(),
            Motion::File => "file",
        }
    }
    /// Reads a name; `demo` (files from before the motions were named) is
    /// the head turn.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Motion::None),
            "demo" => Some(Motion::Demo(MotionKind::HeadTurn)),
            "file" => Some(Motion::File),
            _ => MotionKind::parse(s).map(Motion::Demo),
        }
    }
}

/// A mode's name in files and on the command line.
pub fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Pre => "pre",
        Mode::Post => "post",
    }
}

pub fn parse_mode(s: &str) -> Option<Mode> {
    match s {
        "pre" => Some(Mode::Pre),
        "post" => Some(Mode::Post),
        _ => None,
    }
}

/// A shot's on-demand style-guide set (k-means at `percent`, seeded); a
/// shot without one uses the rig's (the file's style layers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetChoice {
    pub percent: f64,
    pub seed: u64,
}

/// A shot: a frame range, what moves underneath, the mode, the style-guide
/// set, and the keys of its emote weights (sorted by frame).
#[derive(Clone, Debug, PartialEq)]
pub struct DocShot {
    pub name: String,
    pub start: f64,
    pub end: f64,
    pub set: Option<SetChoice>,
    /// Hand-picked style guides of some sim layers (by name: sorted sim-guide
    /// indices), which replace the set's there (style guides added and
    /// removed by hand on the shot's set).
    pub picked: Vec<(String, Vec<u32>)>,
    pub mode: Mode,
    pub motion: Motion,
    pub keys: Vec<Key>,
}

impl DocShot {
    /// The frames a shot plays: every whole frame from its start to its end.
    pub fn frames(&self) -> Vec<f64> {
        let (a, b) = (self.start.ceil(), self.end.floor());
        let n = if b >= a { (b - a) as usize + 1 } else { 0 };
        (0..n).map(|i| a + i as f64).collect()
    }
}

fn invalid(what: impl Into<String>) -> ReadError {
    ReadError::Invalid { what: what.into() }
}

fn check_name(what: &str, name: &str) -> Result<(), ReadError> {
    if name.trim().is_empty() {
        return Err(invalid(format!("{what} name is empty")));
    }
    Ok(())
}

impl Document {
    pub fn emote(&self, name: &str) -> Result<&DocEmote, ReadError> {
        self.emotes.iter().find(|e| e.name == name).ok_or_else(|| {
            let known: Vec<&str> = self.emotes.iter().map(|e| e.name.as_str()).collect();
            invalid(format!(
                "no emote '{name}' ({})",
                if known.is_empty() {
                    "the groom has none".to_string()
                } else {
                    format!("it has {}", known.join(", "))
                }
            ))
        })
    }

    pub fn shot(&self, name: &str) -> Result<&DocShot, ReadError> {
        let i = self.shot_index(name)?;
        Ok(&self.shots[i])
    }

    pub fn shot_mut(&mut self, name: &str) -> Result<&mut DocShot, ReadError> {
        let i = self.shot_index(name)?;
        Ok(&mut self.shots[i])
    }

    fn shot_index(&self, name: &str) -> Result<usize, ReadError> {
        self.shots
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = self.shots.iter().map(|s| s.name.as_str()).collect();
                invalid(format!(
                    "no shot '{name}' ({})",
                    if known.is_empty() {
                        "the groom has none".to_string()
                    } else {
                        format!("it has {}", known.join(", "))
                    }
                ))
            })
    }
}

impl Document {
    /// Adds to emote `emote` (made if the document has none of that name)
    /// the style guides of sim layer `sim_layer` as a session holds them:
    /// their source sim guides and sculpted points (xyz, the same count each).
    pub fn add_emote_layer(
        &mut self,
        emote: &str,
        sim_layer: &str,
        sources: Vec<u32>,
        points: Vec<f32>,
    ) -> Result<(), ReadError> {
        check_name("the emote", emote)?;
        let l = self
            .layers
            .iter()
            .find(|l| l.role == Role::Sim && l.name == sim_layer)
            .ok_or_else(|| {
                invalid(format!(
                    "emote '{emote}': the groom has no sim layer '{sim_layer}'"
                ))
            })?;
        let n = sources.len();
        if n == 0 || points.len() % (3 * n) != 0 || points.len() / (3 * n) < 2 {
            return Err(invalid(format!(
                "emote '{emote}', layer '{sim_layer}': {} coordinates for {n} style guides (xyz, at least 2 points each)",
                points.len()
            )));
        }
        if let Some(&bad) = sources.iter().find(|&&s| s as usize >= l.curves.len()) {
            return Err(invalid(format!(
                "emote '{emote}': source {bad} is not a sim guide of '{sim_layer}' (it has {})",
                l.curves.len()
            )));
        }
        let per = (points.len() / (3 * n)) as u32;
        let curves = CurveSet::uniform(per, points).map_err(|error| ReadError::Curves {
            layer: sim_layer.to_string(),
            error,
        })?;
        let layer = DocLayer {
            name: format!("{sim_layer}_style"),
            scope: l.scope,
            role: Role::Style,
            curves,
            sim_layer: Some(sim_layer.to_string()),
            source: Some(sources),
            samples: Vec::new(),
            width: None,
        };
        match self.emotes.iter_mut().find(|e| e.name == emote) {
            Some(e) => e.layers.push(layer),
            None => self.emotes.push(DocEmote {
                name: emote.to_string(),
                layers: vec![layer],
            }),
        }
        Ok(())
    }
}

/// Adds emote `name`: the sculpt's style layers (as `tuft move --sculpt`
/// takes them: the groom's style layers, same names and curve counts, new
/// points) that differ from the groom's.
pub fn add_emote(mut doc: Document, sculpt: &Document, name: &str) -> Result<Document, ReadError> {
    check_name("the emote", name)?;
    if doc.emotes.iter().any(|e| e.name == name) {
        return Err(invalid(format!(
            "the groom already has an emote '{name}' (remove it first, or pick another name)"
        )));
    }
    let styles: Vec<&DocLayer> = doc
        .layers
        .iter()
        .filter(|l| l.role == Role::Style)
        .collect();
    if styles.is_empty() {
        return Err(invalid(
            "the groom has no style layers (run `tuft style-guides` first)",
        ));
    }
    let mut layers = Vec::new();
    let mut matched = 0;
    for l in styles {
        // By name, as `move --sculpt` matches (a sculpt from another tool
        // has no tuft:role, so it reads as a sim layer).
        let Some(s) = sculpt.layers.iter().find(|s| s.name == l.name) else {
            continue;
        };
        matched += 1;
        if s.curves.len() != l.curves.len() {
            return Err(invalid(format!(
                "sculpt layer '{}' has {} curves, the groom's {}",
                l.name,
                s.curves.len(),
                l.curves.len()
            )));
        }
        let source = l.source.clone().ok_or_else(|| {
            invalid(format!(
                "style layer '{}' has no tuft:source, so an emote cannot say which sim guides it sculpts (run `tuft style-guides` again)",
                l.name
            ))
        })?;
        if s.curves == l.curves {
            continue;
        }
        layers.push(DocLayer {
            name: l.name.clone(),
            scope: l.scope,
            role: Role::Style,
            curves: s.curves.clone(),
            sim_layer: Some(l.sim_layer_name()),
            source: Some(source),
            samples: Vec::new(),
            width: None,
        });
    }
    if matched == 0 {
        let names: Vec<&str> = sculpt.layers.iter().map(|l| l.name.as_str()).collect();
        return Err(invalid(format!(
            "the sculpt has none of the groom's style layers (it has {})",
            if names.is_empty() {
                "no layers".into()
            } else {
                names.join(", ")
            }
        )));
    }
    if layers.is_empty() {
        doc.warnings.push(format!(
            "emote '{name}': the sculpt equals the rest shape, so the emote changes nothing"
        ));
    }
    doc.emotes.push(DocEmote {
        name: name.to_string(),
        layers,
    });
    Ok(doc)
}

/// Removes emote `name` and its weights from every shot's keys.
pub fn remove_emote(mut doc: Document, name: &str) -> Result<Document, ReadError> {
    doc.emote(name)?;
    doc.emotes.retain(|e| e.name != name);
    for s in &mut doc.shots {
        for k in &mut s.keys {
            k.weights.retain(|(n, _)| n != name);
        }
    }
    Ok(doc)
}

/// Checks emote weights: known emotes, finite numbers.
fn check_weights(doc: &Document, weights: &[(String, f64)]) -> Result<(), ReadError> {
    for (n, w) in weights {
        doc.emote(n)?;
        if !w.is_finite() {
            return Err(invalid(format!("emote '{n}': weight {w} is not a number")));
        }
    }
    Ok(())
}

/// Adds shot `name` over frames `start..=end`, on the rig's style guides or
/// an on-demand `set`, in `mode`; it moves with the file's time samples
/// when the file has them, else stands still.
pub fn add_shot(
    mut doc: Document,
    name: &str,
    (start, end): (f64, f64),
    set: Option<SetChoice>,
    mode: Mode,
) -> Result<Document, ReadError> {
    check_name("the shot", name)?;
    if doc.shots.iter().any(|s| s.name == name) {
        return Err(invalid(format!("the groom already has a shot '{name}'")));
    }
    if !start.is_finite() || !end.is_finite() {
        return Err(invalid(format!(
            "shot '{name}': frames {start}-{end} are not numbers"
        )));
    }
    if end < start {
        return Err(invalid(format!(
            "shot '{name}': frames {start}-{end} are out of order (the first frame comes first)"
        )));
    }
    if let Some(s) = set {
        crate::check_range(
            "percent",
            s.percent,
            1e-9,
            100.0,
            "a percentage in (0, 100]",
        )?;
    }
    let motion = if doc.times.is_empty() {
        Motion::None
    } else {
        Motion::File
    };
    doc.shots.push(DocShot {
        name: name.to_string(),
        start,
        end,
        set,
        picked: Vec::new(),
        mode,
        motion,
        keys: Vec::new(),
    });
    Ok(doc)
}

/// Hand-picks shot `shot`'s style guides on sim layer `sim_layer`: these
/// sim guides (sorted and deduplicated here) replace the set's there.
pub fn pick_shot_style_guides(
    mut doc: Document,
    shot: &str,
    sim_layer: &str,
    sources: &[u32],
) -> Result<Document, ReadError> {
    let layer = doc
        .layers
        .iter()
        .find(|l| l.name == sim_layer && l.role == Role::Sim)
        .ok_or_else(|| {
            invalid(format!(
                "shot '{shot}': there is no sim layer '{sim_layer}'"
            ))
        })?;
    let n = layer.curves.len();
    if let Some(&bad) = sources.iter().find(|&&s| s as usize >= n) {
        return Err(invalid(format!(
            "shot '{shot}': sim guide {bad} is not one of {sim_layer}'s {n}"
        )));
    }
    let mut list = sources.to_vec();
    list.sort_unstable();
    list.dedup();
    let s = doc.shot_mut(shot)?;
    s.picked.retain(|(l, _)| l != sim_layer);
    s.picked.push((sim_layer.to_string(), list));
    Ok(doc)
}

/// Sets what moves underneath shot `shot`.
pub fn set_shot_motion(
    mut doc: Document,
    shot: &str,
    motion: Motion,
) -> Result<Document, ReadError> {
    if motion == Motion::File && doc.times.is_empty() {
        return Err(invalid(format!(
            "shot '{shot}': the groom has no time samples to move with (motion 'file')"
        )));
    }
    doc.shot_mut(shot)?.motion = motion;
    Ok(doc)
}

/// Keys `weights` on shot `shot` at `frame` (see [`insert_key`]).
pub fn key_shot(
    mut doc: Document,
    shot: &str,
    frame: f64,
    weights: &[(String, f64)],
    ease: Option<Ease>,
) -> Result<Document, ReadError> {
    doc.shot(shot)?;
    check_weights(&doc, weights)?;
    if !frame.is_finite() {
        return Err(invalid(format!("frame {frame} is not a number")));
    }
    let i = doc.shot_index(shot)?;
    let s = &doc.shots[i];
    if frame < s.start || frame > s.end {
        let w = format!(
            "shot '{shot}': key at frame {frame} is outside its frames {}-{} (it holds the weights beyond them)",
            s.start, s.end
        );
        doc.warnings.push(w);
    }
    insert_key(&mut doc.shots[i].keys, frame, weights, ease);
    Ok(doc)
}
