//! [`Playback`]: the frames a timeline seeks, from Tuft's solver under a
//! demo motion or from a file's time samples (a simulation cache from
//! another tool), and what each frame draws: sim guides, root normals, the
//! posed scalp, and in post-simulation mode the sculpt carried onto it.

use super::motion::{follows_head, MotionKind};
use super::{
    posed_root_frames, posed_scalp, rotate_frames, sim_owners, GroomSim, SimError, SimParams,
    SimTimeline,
};
use crate::error::GroomError;
use crate::groom::Role;
use crate::mesh::PolyMesh;
use crate::share::Share;
use crate::style_mover::Mode;
use crate::styled::{GroomMover, StyledGroom};
use std::cell::RefCell;
use std::fmt;
use std::rc::Rc;

/// What is wrong with a playback request.
#[derive(Clone, Debug, PartialEq)]
pub enum PlaybackError {
    Sim(SimError),
    Groom(GroomError),
    /// A cache playback of a groom whose file has no time samples.
    NoAnimation,
    /// Something only Tuft's solver has, asked of a file's animation.
    NeedsSolver {
        what: &'static str,
    },
}

impl fmt::Display for PlaybackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sim(e) => write!(f, "{e}"),
            Self::Groom(e) => write!(f, "{e}"),
            Self::NoAnimation => write!(
                f,
                "this groom has no animation (a USD file with time-sampled points plays back)"
            ),
            Self::NeedsSolver { what } => write!(
                f,
                "a file's animation was simulated elsewhere: {what} needs Tuft's solver"
            ),
        }
    }
}

impl std::error::Error for PlaybackError {}

impl From<SimError> for PlaybackError {
    fn from(e: SimError) -> Self {
        Self::Sim(e)
    }
}

impl From<GroomError> for PlaybackError {
    fn from(e: GroomError) -> Self {
        Self::Groom(e)
    }
}

/// Where a playback's frames come from.
enum Source {
    /// Tuft's own solver under a named motion.
    Sim(Box<SimTimeline>),
    /// The file's time samples.
    Cache { frame: usize },
}

/// Frames of a groom's sim guides over time, seekable in any order with the
/// same result, and the styling of each frame (post-simulation mode). A
/// playback can be part of one shared by a worker pool
/// ([`Self::solver_share`], [`Self::cache_share`]): it plays only the sim
/// layers its part owns, each with the bits the whole playback gives it.
pub struct Playback {
    source: Source,
    frames: usize,
    fps: f32,
    /// Per groom layer: whether this playback plays it (every sim layer
    /// but the other parts' in a share).
    plays: Vec<bool>,
    /// A file's posed scalp at the frame it was built for (one build per
    /// frame, shared by the root normals, the scalp normals and the styling).
    posed: RefCell<Option<(usize, Rc<PolyMesh>)>>,
}

impl Playback {
    /// The solver: `frames` frames of `motion` at `fps`.
    pub fn solver(
        styled: &StyledGroom,
        motion: MotionKind,
        fps: f32,
        frames: usize,
        params: SimParams,
    ) -> Result<Self, PlaybackError> {
        Self::solver_share(styled, motion, fps, frames, params, Share::WHOLE)
    }

    /// Part `share` of [`Self::solver`]: the sim layers that part owns
    /// ([`sim_owners`]: every worker of a pool computes the same), simulated
    /// and styled with the bits the whole playback gives them.
    pub fn solver_share(
        styled: &StyledGroom,
        motion: MotionKind,
        fps: f32,
        frames: usize,
        params: SimParams,
        share: Share,
    ) -> Result<Self, PlaybackError> {
        let sim = GroomSim::new_share(&styled.groom, params, share)?;
        let t = SimTimeline::new(sim, motion, fps, frames)?;
        Ok(Self {
            source: Source::Sim(Box::new(t)),
            frames,
            fps,
            plays: plays(styled, share),
            posed: RefCell::new(None),
        })
    }

    /// The file's time samples; [`PlaybackError::NoAnimation`] when it has none.
    pub fn cache(styled: &StyledGroom) -> Result<Self, PlaybackError> {
        Self::cache_share(styled, Share::WHOLE)
    }

    /// Part `share` of [`Self::cache`] (the same layers as [`Self::solver_share`]'s).
    pub fn cache_share(styled: &StyledGroom, share: Share) -> Result<Self, PlaybackError> {
        if styled.animation.is_empty() {
            return Err(PlaybackError::NoAnimation);
        }
        Ok(Self {
            source: Source::Cache { frame: 0 },
            frames: styled.animation.frames(),
            fps: styled.animation.fps as f32,
            plays: plays(styled, share),
            posed: RefCell::new(None),
        })
    }

    /// The groom layers this playback plays (every sim layer, or a share's).
    pub fn layers(&self) -> Vec<usize> {
        (0..self.plays.len()).filter(|&l| self.plays[l]).collect()
    }

    pub fn frame(&self) -> usize {
        match &self.source {
            Source::Sim(t) => t.frame(),
            Source::Cache { frame } => *frame,
        }
    }
    pub fn frame_count(&self) -> usize {
        self.frames
    }
    pub fn fps(&self) -> f32 {
        self.fps
    }
    /// Whether the frames come from the file rather than the solver.
    pub fn is_cache(&self) -> bool {
        matches!(self.source, Source::Cache { .. })
    }

    /// Goes to `frame` (clamped); returns the solver steps it took.
    pub fn seek(&mut self, frame: usize) -> Result<usize, PlaybackError> {
        match &mut self.source {
            Source::Sim(t) => Ok(t.seek(frame)?),
            Source::Cache { frame: f } => {
                *f = frame.min(self.frames - 1);
                Ok(0)
            }
        }
    }

    /// A file's scalp at the current frame (`None`: the scalp is still, or
    /// the frames come from the solver).
    fn posed_mesh(&self, styled: &StyledGroom) -> Result<Option<Rc<PolyMesh>>, GroomError> {
        let Source::Cache { frame } = &self.source else {
            return Ok(None);
        };
        let Some(p) = styled.animation.scalp.get(*frame) else {
            return Ok(None);
        };
        if let Some((f, m)) = self.posed.borrow().as_ref() {
            if f == frame {
                return Ok(Some(m.clone()));
            }
        }
        let m = Rc::new(posed_scalp(&styled.groom.scalp, p)?);
        *self.posed.borrow_mut() = Some((*frame, m.clone()));
        Ok(Some(m))
    }

    /// Writes the sim guides of groom layer `layer` at the current frame
    /// into `out` (the rest for layers that do not move).
    fn write_points(
        &self,
        styled: &StyledGroom,
        layer: usize,
        out: &mut Vec<f32>,
    ) -> Result<(), GroomError> {
        let l = styled.groom.layer(layer)?;
        if l.role == Role::Sim && !self.plays.get(layer).copied().unwrap_or(false) {
            return Err(GroomError::InvalidParameter {
                name: "layer of a shared playback",
                value: layer as f64,
                expected: "a sim layer this part plays (another part of the pool plays this one)",
            });
        }
        match &self.source {
            Source::Sim(t) => match t.sim().layers.iter().find(|s| s.layer == layer) {
                Some(s) => {
                    out.resize(3 * s.sim.point_count(), 0.0);
                    s.sim.write_points(out);
                }
                None => {
                    out.clear();
                    out.extend_from_slice(l.curves.points());
                }
            },
            Source::Cache { frame } => {
                out.clear();
                out.extend_from_slice(styled.animation.layer_points(
                    layer,
                    *frame,
                    l.curves.points(),
                ));
            }
        }
        Ok(())
    }

    /// The sim guides of groom layer `layer` at the current frame.
    pub fn points(&self, styled: &StyledGroom, layer: usize) -> Result<Vec<f32>, GroomError> {
        let mut out = Vec::new();
        self.write_points(styled, layer, &mut out)?;
        Ok(out)
    }

    /// The style guides of groom layer `layer` at the current frame, as
    /// `mover` styles it: in post-simulation mode its tracked sculpts (after
    /// [`Self::apply_to`]); in pre-simulation mode each style guide's source
    /// sim guide as the frame has it (the sculpted rest, simulated), so they
    /// move with the hair they style. Empty for a layer without style guides.
    pub fn style_points(
        &self,
        styled: &StyledGroom,
        mover: &GroomMover,
        layer: usize,
    ) -> Result<Vec<f32>, GroomError> {
        let n = mover.style_count(layer);
        if n == 0 {
            styled.groom.layer(layer)?;
            return Ok(Vec::new());
        }
        if mover.mode() == Mode::Post {
            let all: Vec<u32> = (0..n as u32).collect();
            return mover.sculpts(layer, &all);
        }
        mover.style_points_on(layer, &self.points(styled, layer)?)
    }

    /// Root normals (xyz per curve) of groom layer `layer` at the current
    /// frame: the rest normals turned with the layer's transform (solver),
    /// or the posed scalp's (a file's animation).
    pub fn root_normals(&self, styled: &StyledGroom, layer: usize) -> Result<Vec<f32>, GroomError> {
        let l = styled.groom.layer(layer)?;
        let posed = self.posed_mesh(styled)?;
        let mut out = crate::render_hairs::root_normals_on(
            posed.as_deref().unwrap_or(&styled.groom.scalp),
            l,
        );
        if let Source::Sim(t) = &self.source {
            let (h, b) = t.transforms();
            let r = if follows_head(l.scope) { h } else { b };
            let q = glam::DQuat::from_xyzw(
                r.rotation.x as f64,
                r.rotation.y as f64,
                r.rotation.z as f64,
                r.rotation.w as f64,
            )
            .normalize();
            for n in out.chunks_exact_mut(3) {
                let r = q * glam::DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                n.copy_from_slice(&[r.x as f32, r.y as f32, r.z as f32]);
            }
        }
        Ok(out)
    }

    /// The scalp's vertex normals at the current frame: the rest normals
    /// turned with each vertex's transform (solver), or the posed scalp's.
    pub fn scalp_normals(&self, styled: &StyledGroom) -> Result<Vec<f32>, GroomError> {
        Ok(match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                t.sim().pose_scalp_normals(&styled.groom.scalp, &h, &b)
            }
            Source::Cache { .. } => match self.posed_mesh(styled)? {
                Some(m) => m.vertex_normals_f32(),
                None => styled.groom.scalp.vertex_normals_f32(),
            },
        })
    }

    /// The scalp's positions at the current frame.
    pub fn scalp(&self, styled: &StyledGroom) -> Vec<f32> {
        match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                t.sim().pose_scalp(&styled.groom.scalp, &h, &b)
            }
            Source::Cache { frame } => styled
                .animation
                .scalp
                .get(*frame)
                .cloned()
                .unwrap_or_else(|| styled.groom.scalp.positions().to_vec()),
        }
    }

    /// Pre-simulation mode: the mover's current output (the sculpted sim
    /// guides at rest) becomes the rest the solver runs from; back to frame 0.
    pub fn set_rest(&mut self, mover: &GroomMover) -> Result<(), PlaybackError> {
        match &mut self.source {
            Source::Sim(t) => Ok(t.set_rest_points(mover.output())?),
            Source::Cache { .. } => Err(PlaybackError::NeedsSolver {
                what: "pre-simulation styling",
            }),
        }
    }

    /// Pre-simulation mode with a rest that changes over time (a shot's
    /// keyed emotes): the mover's current output becomes the rest the
    /// solver pulls toward from the next step on; the frame stays.
    pub fn restyle(&mut self, mover: &GroomMover) -> Result<(), PlaybackError> {
        match &mut self.source {
            Source::Sim(t) => Ok(t.restyle(mover.output())?),
            Source::Cache { .. } => Err(PlaybackError::NeedsSolver {
                what: "pre-simulation styling",
            }),
        }
    }

    /// Sets the solver parameters of simulated layer `i` (of the whole
    /// groom's: the `i`-th sim layer with curves) and starts over at frame 0.
    /// A share that does not play that layer only starts over.
    pub fn set_params(
        &mut self,
        styled: &StyledGroom,
        i: usize,
        params: SimParams,
    ) -> Result<(), PlaybackError> {
        let layer = styled
            .groom
            .layers
            .iter()
            .enumerate()
            .filter(|(_, l)| l.role == Role::Sim && !l.curves.is_empty())
            .nth(i)
            .map(|(li, _)| li);
        match &mut self.source {
            Source::Sim(t) => {
                // Its place among this part's simulated layers (past the end: none).
                let at = layer
                    .and_then(|li| t.sim().layers.iter().position(|s| s.layer == li))
                    .unwrap_or(usize::MAX);
                Ok(t.set_params(at, params)?)
            }
            Source::Cache { .. } => Err(PlaybackError::NeedsSolver {
                what: "solver parameters",
            }),
        }
    }

    /// Post-simulation mode: puts the current frame into `mover`: its sim
    /// guides become this frame's, the style guides track them and the
    /// sculpt is reapplied on top (read the result with `mover.moved`;
    /// brushing afterwards edits this frame). Returns how many sim guides
    /// the sculpt moved. A pre-simulation mover is left as it is: its output
    /// is the rest the solver runs from, and the frames are [`Self::points`].
    pub fn apply_to(
        &self,
        styled: &StyledGroom,
        mover: &mut GroomMover,
    ) -> Result<usize, GroomError> {
        let mut moved = 0;
        for (li, layer) in styled.groom.layers.iter().enumerate() {
            if layer.role != Role::Sim || !self.plays[li] {
                continue;
            }
            // This frame's sim guides, written in place (no new buffers per frame).
            moved +=
                self.style_layer(styled, mover, li, |out| self.write_points(styled, li, out))?;
        }
        Ok(moved)
    }

    /// [`Self::apply_to`] for one sim layer that another part of a shared
    /// playback plays: `points` are its sim guides at this frame as that
    /// part has them ([`Self::points`] there), and `mover` styles them as a
    /// playback of the whole groom would (the same bits). The worker showing
    /// the groom gives its mover the whole frame this way before an edit.
    /// Returns how many sim guides the sculpt moved.
    pub fn apply_given(
        &self,
        styled: &StyledGroom,
        mover: &mut GroomMover,
        layer: usize,
        points: &[f32],
    ) -> Result<usize, GroomError> {
        let l = styled.groom.layer(layer)?;
        let want = l.curves.points().len();
        if l.role != Role::Sim || points.len() != want {
            return Err(GroomError::InvalidParameter {
                name: "points of a shared playback's layer",
                value: points.len() as f64,
                expected: "a sim layer's points at this frame (3 floats per point of the layer)",
            });
        }
        self.style_layer(styled, mover, layer, |out| {
            out.clear();
            out.extend_from_slice(points);
            Ok(())
        })
    }

    /// Post-simulation styling of groom layer `li` at this frame: `fill`
    /// writes its sim guides into the mover's current buffer, then the style
    /// guides track them and the sculpt rides on top.
    fn style_layer(
        &self,
        styled: &StyledGroom,
        mover: &mut GroomMover,
        li: usize,
        fill: impl FnOnce(&mut Vec<f32>) -> Result<(), GroomError>,
    ) -> Result<usize, GroomError> {
        if mover.mode() != Mode::Post {
            return Ok(0);
        }
        let layer = styled.groom.layer(li)?;
        let crate::styled::Buffers {
            mover: m,
            offsets,
            current,
            out,
        } = mover.buffers_mut();
        fill(&mut current[li])?;
        let Some(lm) = m.layers[li].as_mut() else {
            out[li].clone_from(&current[li]);
            return Ok(0);
        };
        let frames = match &self.source {
            Source::Sim(t) => {
                let (h, b) = t.transforms();
                // The layer's transform as the solver has it; a layer another
                // part simulates follows the head or the body by its scope,
                // as the solver's does.
                let r = match t.sim().layers.iter().position(|s| s.layer == li) {
                    Some(i) => Some(t.sim().layer_transform(i, &h, &b).rotation),
                    // One of this part's that the solver has not (no curves).
                    None if self.plays[li] => None,
                    None if follows_head(layer.scope) => Some(h.rotation),
                    None => Some(b.rotation),
                };
                r.and_then(|r| rotate_frames(lm.rest_frames(), r))
            }
            Source::Cache { .. } => self
                .posed_mesh(styled)?
                .as_deref()
                .map(|p| posed_root_frames(p, &layer.roots)),
        };
        out[li].resize(current[li].len(), 0.0);
        Ok(lm
            .post_frame(&current[li], &offsets[li], frames, &mut out[li])?
            .len())
    }
}

/// Per groom layer of `styled`: whether part `share` of a playback plays it.
fn plays(styled: &StyledGroom, share: Share) -> Vec<bool> {
    let owners = sim_owners(&styled.groom, share.of);
    let g = &styled.groom;
    (0..g.layers.len())
        .map(|l| g.layers[l].role == Role::Sim && share.owns(&owners, l))
        .collect()
}
