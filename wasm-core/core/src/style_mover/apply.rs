//! Applying the interpolated sculpt to the sim guides: per segment the
//! UpRef rotation and scale between the interpolated rest and sculpt,
//! accumulated from the root (an unchanged sculpt leaves the points bitwise).
use super::*;

impl LayerMover {
    /// Applies the sculpt to the current sim guides of the layer
    /// (`current`/`out`: xyz points in the layer's curve layout).
    pub fn apply(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
    ) -> Result<(), GroomError> {
        let n = self.sim_count();
        self.apply_rows(
            offsets,
            current,
            out,
            (0..n as u32).collect::<Vec<_>>().as_slice(),
        )
    }

    /// [`Self::apply`] for a subset of sim guides (e.g. those a brush touched).
    pub fn apply_rows(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
    ) -> Result<(), GroomError> {
        self.apply_in_frames(offsets, current, out, rows, None)
    }

    /// Pre-simulation on a posed scalp (algorithms.md §5.6): the interpolated
    /// local curves are pose-independent, so only the sim roots' frames are
    /// re-evaluated on `posed` (same topology as the rest scalp, same root
    /// bindings). `current` are the sim guides warped to the pose
    /// ([`warp_to_pose`]).
    pub fn apply_posed(
        &self,
        posed: &crate::mesh::PolyMesh,
        roots: &crate::groom::RootBindings,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
    ) -> Result<(), GroomError> {
        if roots.len() != self.sim_count() {
            return Err(GroomError::LengthMismatch {
                what: "root bindings of the posed layer",
                expected: self.sim_count(),
                got: roots.len(),
            });
        }
        if let Some(&t) = roots
            .triangle
            .iter()
            .find(|&&t| t as usize >= posed.triangles().len())
        {
            return Err(GroomError::InvalidParameter {
                name: "root triangle",
                value: t as f64,
                expected: "a triangle of the posed scalp",
            });
        }
        let frames = crate::interpolation::root_frames(posed, roots);
        let rows: Vec<u32> = (0..self.sim_count() as u32).collect();
        self.apply_in_frames(offsets, current, out, &rows, Some(&frames))
    }

    pub(super) fn apply_in_frames(
        &self,
        offsets: &[u32],
        current: &[f32],
        out: &mut [f32],
        rows: &[u32],
        posed: Option<&[Frame]>,
    ) -> Result<(), GroomError> {
        if offsets.len() != self.sim_count() + 1
            || current.len() != out.len()
            || current.len() < 3 * *offsets.last().unwrap_or(&0) as usize
        {
            return Err(GroomError::LengthMismatch {
                what: "sim-guide buffers of the layer",
                expected: 3 * *offsets.last().unwrap_or(&0) as usize,
                got: current.len().min(out.len()),
            });
        }
        let mut degenerate = 0usize;
        let mut seg_map = Vec::new();
        let mut valid: Vec<bool> = Vec::with_capacity(self.segs);
        let mut scales: Vec<f64> = Vec::with_capacity(self.segs);
        let mut source: Vec<u32> = Vec::with_capacity(self.segs);
        // The row's interpolated rest and sculpt, widened once.
        let (mut ra, mut rb): (Vec<Enc>, Vec<Enc>) = Default::default();
        for &r in rows {
            let r = r as usize;
            let (s, e) = (offsets[r] as usize, offsets[r + 1] as usize);
            out[3 * s..3 * e].copy_from_slice(&current[3 * s..3 * e]);
            let p = |k: usize| {
                DVec3::new(
                    current[3 * k] as f64,
                    current[3 * k + 1] as f64,
                    current[3 * k + 2] as f64,
                )
            };
            let nseg = e - s - 1;
            segment_map(nseg, self.segs, &mut seg_map, (s..e).map(p));
            match &self.weights {
                Weights::Surface(_) => {
                    if self.sim_rows_identity(r) || self.stale[r] {
                        continue;
                    }
                    let f = posed.map_or_else(|| self.sim_frame(r), |fr| fr[r]);
                    let at = r * self.segs..(r + 1) * self.segs;
                    ra.clear();
                    ra.extend(self.rest_at_sim[at.clone()].iter().map(wide));
                    rb.clear();
                    rb.extend(self.sculpt_at_sim[at].iter().map(wide));
                    let wsum = self.row_weight(r);
                    scales.clear();
                    scales.extend(rb.iter().map(|b| Self::segment_scale(*b, wsum)));
                    // Which interpolated segments are usable (long enough, and
                    // not where the influences cancel); a degenerate one
                    // borrows the nearest valid segment (prefer j−1).
                    valid.clear();
                    valid.extend(
                        (0..self.segs).map(|j| self.segment_valid(ra[j], rb[j], scales[j])),
                    );
                    source.clear();
                    for j in 0..self.segs {
                        if valid[j] {
                            source.push(j as u32);
                        } else {
                            degenerate += 1;
                            let k = (0..self.segs)
                                .filter(|&k| valid[k])
                                .min_by_key(|&k| k.abs_diff(j) * 2 + (k > j) as usize);
                            source.push(k.map_or(u32::MAX, |k| k as u32));
                        }
                    }
                    let mut disp = DVec3::ZERO;
                    for i in 0..nseg {
                        let j = source[seg_map[i]];
                        let sj = scales[seg_map[i]];
                        let xf = if j == u32::MAX {
                            // No usable direction anywhere on the row: the
                            // length channel alone.
                            if sj == 1.0 {
                                SegXf::Identity
                            } else {
                                SegXf::Matrix {
                                    r: DMat3::IDENTITY,
                                    s: sj,
                                }
                            }
                        } else {
                            self.segment_transform(ra[j as usize], rb[j as usize], sj)
                        };
                        if xf == SegXf::Identity {
                            if disp != DVec3::ZERO {
                                let q = p(s + i + 1) + disp;
                                out[3 * (s + i + 1)..3 * (s + i + 2)]
                                    .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                            }
                            continue;
                        }
                        let ei = f.to_local(p(s + i + 1) - p(s + i));
                        let d = f.to_world(xf.apply(ei) - ei);
                        disp += d;
                        if disp != DVec3::ZERO {
                            let q = p(s + i + 1) + disp;
                            out[3 * (s + i + 1)..3 * (s + i + 2)]
                                .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                        }
                    }
                }
                Weights::Kernel {
                    variant,
                    weights,
                    sim_frames,
                    style_frames,
                } => {
                    let b = &weights.bindings[r];
                    let frame_of = |k: usize| posed.map_or(sim_frames[k], |fr| fr[k]);
                    let nr = frame_of(r).n;
                    let mut w = b.weights;
                    if let KernelVariant::RotatedDelta { gate: true } = variant {
                        for k in 0..w.len() {
                            w[k] *= nr
                                .dot(
                                    posed
                                        .map_or(style_frames[b.guides[k] as usize], |fr| {
                                            fr[self.style[b.guides[k] as usize] as usize]
                                        })
                                        .n,
                                )
                                .max(0.0);
                        }
                        let sum: f64 = w.iter().sum();
                        if sum > 0.0 {
                            w.iter_mut().for_each(|x| *x /= sum);
                        }
                    }
                    let x0 = p(s);
                    for i in 1..e - s {
                        let j = (i * (self.points - 1) + (nseg / 2)) / nseg.max(1);
                        let j = j.min(self.points - 1);
                        let mut acc = DVec3::ZERO;
                        for k in 0..b.guides.len() {
                            if w[k] == 0.0 {
                                continue;
                            }
                            let g = b.guides[k] as usize;
                            let rest = self.rest(g);
                            let sc = self.sculpt(g);
                            let ng = posed
                                .map_or(style_frames[g], |fr| fr[self.style[g] as usize])
                                .n;
                            acc += w[k]
                                * match variant {
                                    KernelVariant::WorldDelta => {
                                        (sc[j] - sc[0]) - (rest[j] - rest[0])
                                    }
                                    KernelVariant::RotatedDelta { .. } => rotate_min_arc(
                                        ng,
                                        nr,
                                        (sc[j] - sc[0]) - (rest[j] - rest[0]),
                                    ),
                                    KernelVariant::Shape => rotate_min_arc(ng, nr, sc[j] - sc[0]),
                                };
                        }
                        let q = match variant {
                            KernelVariant::Shape => x0 + acc,
                            _ => p(s + i) + acc,
                        };
                        if acc != DVec3::ZERO {
                            out[3 * (s + i)..3 * (s + i + 1)]
                                .copy_from_slice(&[q.x as f32, q.y as f32, q.z as f32]);
                        }
                    }
                }
            }
        }
        self.degenerate_segments.set(degenerate);
        Ok(())
    }

    pub(super) fn sim_rows_identity(&self, r: usize) -> bool {
        match &self.weights {
            Weights::Surface(s) => s.identity[r],
            Weights::Kernel { .. } => false,
        }
    }

    /// `Σ |W|` of sim root `r`'s influences (surface weights).
    pub(super) fn row_weight(&self, r: usize) -> f64 {
        match &self.weights {
            Weights::Surface(s) => s.influences.row(r).map(|k| s.influences.w[k].abs()).sum(),
            Weights::Kernel { .. } => 1.0,
        }
    }

    /// Whether both interpolated segments define a direction: long enough,
    /// and not where neighbouring influences cancel: the interpolated vector
    /// below [`CANCELLATION`] of the weighted rest lengths it was summed
    /// from (`Σ |W| ℓ`, channel 3 of the interpolated rest; scaled by the
    /// length channel `s` for the sculpt).
    #[inline]
    pub(super) fn segment_valid(&self, a: Enc, b: Enc, s: f64) -> bool {
        let eps2 = (1e-6 * self.mean_seg).powi(2);
        let (na, nb) = (
            a[0] * a[0] + a[1] * a[1] + a[2] * a[2],
            b[0] * b[0] + b[1] * b[1] + b[2] * b[2],
        );
        let m = CANCELLATION * a[3];
        na >= eps2 && nb >= eps2 && na >= m * m && nb >= (m * s).powi(2)
    }

    /// The length channel of one interpolated segment: the geometric mean of
    /// the influencing style guides' length ratios with weights `|W|`,
    /// `exp(Σ |W| ln ρ / Σ |W|)` — always between the smallest and the
    /// largest ratio of the style guides that influence it (never a ratio of
    /// two interpolated lengths, which cancel towards zero where weights
    /// change sign).
    #[inline]
    pub(super) fn segment_scale(b: Enc, wsum: f64) -> f64 {
        if b[3] == 0.0 || !(wsum > 0.0) {
            return 1.0;
        }
        let x = b[3] / wsum;
        if x.abs() < 1e-4 {
            // A length kept to rounding (any rotation of a style guide): the
            // series to x³, whose remainder (< x⁴/24 < 5e-18) is below half
            // an ulp of 1, saves the call.
            1.0 + x * (1.0 + x * (0.5 + x * (1.0 / 6.0)))
        } else {
            x.exp()
        }
    }

    /// `e ↦ s R e` between interpolated rest `a` and sculpt `b` (both valid).
    #[inline]
    pub(super) fn segment_transform(&self, a: Enc, b: Enc, s: f64) -> SegXf {
        if a[..3] == b[..3] && s == 1.0 {
            return SegXf::Identity;
        }
        let va = DVec3::new(a[0], a[1], a[2]);
        let vb = DVec3::new(b[0], b[1], b[2]);
        let s = if self.length_channel {
            s
        } else {
            // The interpolated vectors' ratio, held within a factor 2.
            (vb.length_squared() / va.length_squared())
                .sqrt()
                .clamp(0.5, 2.0)
        };
        upref_xf(va, vb, s)
    }
}
