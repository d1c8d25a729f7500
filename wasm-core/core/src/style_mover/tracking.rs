//! Post-simulation tracking (talk §3): the style guides follow their
//! simulated sim guides on every frame and the sculpt is re-derived there;
//! curves warped from the rest scalp onto a posed one.
use super::*;

impl LayerMover {
    /// Post-simulation tracking deformer, one frame (algorithms.md §5.6): each
    /// style guide's rest becomes an exact copy of its source sim guide in
    /// `sim_points` (the layer's curve layout), its sculpt is re-derived by
    /// applying its stored per-segment transforms in its root frame, and the
    /// interpolations are recomputed at the sim roots a sculpted style guide
    /// influences. `frames`: the sim roots' frames on the posed scalp of this
    /// frame (`None`: the rest scalp). Returns the sim roots whose result can
    /// differ from the simulation (sorted); every other sim guide is the
    /// simulation exactly. Only a per-style-guide encoding is redone for the
    /// rest, so the cost follows the sculpted area, not the layer.
    pub fn track(
        &mut self,
        sim_points: &[f32],
        offsets: &[u32],
        frames: Option<Vec<Frame>>,
    ) -> Result<Vec<u32>, GroomError> {
        let n = self.sim_count();
        if offsets.len() != n + 1 || sim_points.len() < 3 * *offsets.last().unwrap_or(&0) as usize {
            return Err(GroomError::LengthMismatch {
                what: "simulated sim-guide points of the layer",
                expected: 3 * *offsets.last().unwrap_or(&0) as usize,
                got: sim_points.len(),
            });
        }
        if let Some(f) = &frames {
            if f.len() != n {
                return Err(GroomError::LengthMismatch {
                    what: "posed root frames of the layer (one per sim guide)",
                    expected: n,
                    got: f.len(),
                });
            }
        }
        if let Some(k) = sim_points.iter().position(|x| !x.is_finite()) {
            return Err(GroomError::InvalidParameter {
                name: "simulated point",
                value: k as f64 / 3.0,
                expected: "finite coordinates",
            });
        }
        self.pose = frames;
        self.on_frame = false;
        let mut rest = Vec::with_capacity(self.points);
        let mut hit = vec![false; n];
        for g in 0..self.style.len() {
            let s = self.style[g] as usize;
            rest.clear();
            rest.extend((offsets[s] as usize..offsets[s + 1] as usize).map(|k| {
                DVec3::new(
                    sim_points[3 * k] as f64,
                    sim_points[3 * k + 1] as f64,
                    sim_points[3 * k + 2] as f64,
                )
            }));
            let rest = resample(&rest, self.points);
            let f = self.style_frame(g);
            let base = g * self.points;
            let sculpted = self.is_sculpted(g);
            self.sculpt_pts[base] = rest[0];
            let mut disp = DVec3::ZERO;
            for j in 0..self.segs {
                let q = if sculpted {
                    let t = self.transforms[g * self.segs + j];
                    let e = f.to_local(rest[j + 1] - rest[j]);
                    disp += f.to_world((t.r * e) * t.s - e);
                    if disp == DVec3::ZERO {
                        rest[j + 1]
                    } else {
                        rest[j + 1] + disp
                    }
                } else {
                    rest[j + 1]
                };
                self.sculpt_pts[base + j + 1] = q;
            }
            self.rest_pts[base..base + self.points].copy_from_slice(&rest);
            let mut enc = vec![[0.0; 4]; self.segs];
            self.encode_curve(g, &rest, &mut enc);
            put(
                &mut self.rest_enc,
                &mut self.rest_lanes,
                self.segs,
                g,
                enc.iter().copied(),
            );
            if sculpted {
                self.encode_sculpt(g);
                for &r in &self.inverse[g] {
                    hit[r as usize] = true;
                }
            } else {
                put(
                    &mut self.sculpt_enc,
                    &mut self.sculpt_lanes,
                    self.segs,
                    g,
                    unsculpted(&enc),
                );
            }
        }
        let rows: Vec<u32> = (0..n as u32).filter(|&r| hit[r as usize]).collect();
        // Every row is out of date; the hit rows are brought up to date (the
        // others are the identity, and refresh on demand).
        self.stale.iter_mut().for_each(|s| *s = true);
        self.drifted.iter_mut().for_each(|d| *d = false);
        self.refresh_tracked(&rows);
        Ok(rows)
    }

    /// The interpolated rest and sculpt at tracked sim roots: the rest in
    /// full, the sculpt as the rest plus the sculpted style guides' part
    /// (`Σ Ω (sculpt − rest)` over sculpted influences only), so a local
    /// sculpt costs one interpolation, not two.
    pub(super) fn refresh_tracked(&mut self, rows: &[u32]) {
        let Weights::Surface(s) = &self.weights else {
            // Kernel weights read the style guides' points directly.
            for &r in rows {
                self.stale[r as usize] = false;
            }
            return;
        };
        let segs = self.segs;
        // Sculpt − rest of each sculpted style guide.
        let mut delta_at = vec![u32::MAX; self.style.len()];
        let mut delta: Vec<Lane> = Vec::new();
        for (g, at) in delta_at.iter_mut().enumerate() {
            let (a, b) = (
                &self.rest_lanes[g * segs..(g + 1) * segs],
                &self.sculpt_lanes[g * segs..(g + 1) * segs],
            );
            if a.iter()
                .zip(b)
                .any(|(x, y)| x[..3] != y[..3] || y[3] != 0.0)
            {
                *at = (delta.len() / segs) as u32;
                // Channel 3 of a sculpt is its log length ratio, added whole.
                delta.extend(
                    a.iter()
                        .zip(b)
                        .map(|(x, y)| [y[0] - x[0], y[1] - x[1], y[2] - x[2], y[3]]),
                );
            }
        }
        let inf = &s.influences;
        let mut ra = vec![[0.0; 4]; segs];
        for &r in rows {
            let r = r as usize;
            ra.iter_mut().for_each(|x| *x = [0.0; 4]);
            let weight = |k: usize| (inf.omega[k].re, inf.omega[k].im, inf.w[k]);
            let rest = &self.rest_lanes;
            accumulate_all(
                &mut ra,
                inf.row(r).map(|k| {
                    let g = inf.style[k] as usize;
                    (&rest[g * segs..(g + 1) * segs], weight(k))
                }),
            );
            let rb = &mut self.sculpt_at_sim[r * segs..(r + 1) * segs];
            for (b, a) in rb.iter_mut().zip(&ra) {
                *b = [a[0], a[1], a[2], 0.0];
            }
            accumulate_changes(rb, inf, r, &delta_at, &delta);
            self.rest_at_sim[r * segs..(r + 1) * segs].copy_from_slice(&ra);
            self.stale[r] = false;
        }
    }

    /// One post-simulation frame: [`Self::track`] then the mover on the
    /// tracked rows; `out` (the layer's curve layout) gets the simulation
    /// with the sculpt ridden on it. Returns the rows that the sculpt moved.
    pub fn post_frame(
        &mut self,
        sim_points: &[f32],
        offsets: &[u32],
        frames: Option<Vec<Frame>>,
        out: &mut [f32],
    ) -> Result<Vec<u32>, GroomError> {
        let rows = self.track(sim_points, offsets, frames)?;
        self.on_frame = true;
        if out.len() != sim_points.len() {
            return Err(GroomError::LengthMismatch {
                what: "post-simulation output buffer",
                expected: sim_points.len(),
                got: out.len(),
            });
        }
        out.copy_from_slice(sim_points);
        self.apply_in_frames(offsets, sim_points, out, &rows, self.pose.as_deref())?;
        Ok(rows)
    }
}

/// Warps curves bound to the rest scalp onto a posed scalp of the same
/// topology: `p_pose = x_pose + F_pose F_restᵀ (p − x_rest)` with each root's
/// frame from [`crate::interpolation::root_frame`] on either mesh.
pub fn warp_to_pose(
    rest: &crate::mesh::PolyMesh,
    posed: &crate::mesh::PolyMesh,
    roots: &crate::groom::RootBindings,
    curves: &crate::curves::CurveSet,
) -> Result<Vec<f32>, GroomError> {
    if rest.topology() != posed.topology() {
        return Err(GroomError::InvalidParameter {
            name: "posed scalp",
            value: posed.face_count() as f64,
            expected: "the rest scalp's topology (same faces, same vertex count)",
        });
    }
    if roots.len() != curves.len() {
        return Err(GroomError::LengthMismatch {
            what: "root bindings (one per curve)",
            expected: curves.len(),
            got: roots.len(),
        });
    }
    let mut out = Vec::with_capacity(curves.points().len());
    for c in 0..curves.len() {
        let (t, u, v) = (
            roots.triangle[c] as usize,
            roots.uv[2 * c] as f64,
            roots.uv[2 * c + 1] as f64,
        );
        let (fa, fb) = (
            crate::interpolation::root_frame(rest, t, u, v),
            crate::interpolation::root_frame(posed, t, u, v),
        );
        let (xa, xb) = (rest.triangle_point(t, u, v), posed.triangle_point(t, u, v));
        for i in 0..curves.curve_len(c) {
            let q = xb + fb.to_world(fa.to_local(curves.point(c, i) - xa));
            out.extend([q.x as f32, q.y as f32, q.z as f32]);
        }
    }
    Ok(out)
}
