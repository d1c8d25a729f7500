//! Encoding curves per segment in their root frames, interpolating the
//! encodings to the sim roots, and storing sculpts (what a brush step or a
//! sculpt change updates).
use super::*;

impl LayerMover {
    pub(super) fn build_inverse(&mut self, n: usize) {
        for r in 0..n {
            match &self.weights {
                Weights::Surface(s) => {
                    for k in s.influences.row(r) {
                        self.inverse[s.influences.style[k] as usize].push(r as u32);
                    }
                }
                Weights::Kernel { weights, .. } => {
                    let b = &weights.bindings[r];
                    for k in 0..b.guides.len() {
                        if b.weights[k] != 0.0 {
                            let list = &mut self.inverse[b.guides[k] as usize];
                            if list.last() != Some(&(r as u32)) {
                                list.push(r as u32);
                            }
                        }
                    }
                }
            }
        }
    }

    pub(super) fn encode_curve(&self, g: usize, pts: &[DVec3], out: &mut [Enc]) {
        let f = self.style_frame(g);
        for j in 0..self.segs {
            let e = pts[j + 1] - pts[j];
            let l = f.to_local(e);
            out[j] = [l.x, l.y, l.z, e.length()];
        }
    }

    pub(super) fn encode_all(&self, pts: &[DVec3]) -> Vec<Enc> {
        let mut out = vec![[0.0; 4]; self.style.len() * self.segs];
        for g in 0..self.style.len() {
            let (s, e) = (g * self.points, (g + 1) * self.points);
            self.encode_curve(g, &pts[s..e], &mut out[g * self.segs..(g + 1) * self.segs]);
        }
        out
    }

    /// Interpolated encoding at sim root `r` (surface weights only).
    pub(super) fn interpolate_row(&self, enc: &[Lane], r: usize, out: &mut [Lane]) {
        out.iter_mut().for_each(|x| *x = [0.0; 4]);
        if let Weights::Surface(s) = &self.weights {
            let inf = &s.influences;
            let segs = self.segs;
            accumulate_all(
                out,
                inf.row(r).map(|k| {
                    let g = inf.style[k] as usize;
                    (
                        &enc[g * segs..(g + 1) * segs],
                        (inf.omega[k].re, inf.omega[k].im, inf.w[k]),
                    )
                }),
            );
        }
    }

    pub(super) fn interpolate_all(&self, enc: &[Lane]) -> Vec<Lane> {
        let n = self.sim_count();
        let mut out = vec![[0.0; 4]; n * self.segs];
        for r in 0..n {
            self.interpolate_row(enc, r, &mut out[r * self.segs..(r + 1) * self.segs]);
        }
        out
    }

    /// Sets the sculpts of several style guides at once (`points`: their xyz
    /// points concatenated, `points_per_style_guide()` each) and refreshes
    /// each affected sim root once. Returns the affected sim roots (sorted).
    pub fn set_sculpts(&mut self, guides: &[u32], points: &[f32]) -> Result<Vec<u32>, GroomError> {
        let per = self.check_sculpts(guides, points)?;
        for (k, &g) in guides.iter().enumerate() {
            self.store_sculpt(g as usize, &points[k * per..(k + 1) * per])?;
        }
        let rows = self.rows_of(guides);
        self.refresh_rows(&rows);
        Ok(rows)
    }

    /// [`Self::set_sculpts`] for a step of a stroke still being dragged: each
    /// affected sim root gets only the change of the style guides set here,
    /// `Σ Ω (new − old)` over their influences (about a third of a root's
    /// influences on a brush step), instead of every influence again. The
    /// sums differ from a full refresh only by rounding; such roots are
    /// marked, and [`Self::settle`] (the stroke's end) brings them to the
    /// exact interpolation, the bits of [`Self::set_sculpts`].
    pub fn drag_sculpts(&mut self, guides: &[u32], points: &[f32]) -> Result<Vec<u32>, GroomError> {
        if !matches!(self.weights, Weights::Surface(_)) {
            return self.set_sculpts(guides, points);
        }
        let per = self.check_sculpts(guides, points)?;
        let segs = self.segs;
        // Each style guide's encoding before this step (the first time it
        // appears, should it appear twice), then the change.
        let mut delta_at = vec![u32::MAX; self.style.len()];
        let mut delta: Vec<Lane> = Vec::with_capacity(guides.len() * segs);
        for &g in guides {
            let at = &mut delta_at[g as usize];
            if *at == u32::MAX {
                *at = (delta.len() / segs) as u32;
                let g = g as usize;
                delta.extend_from_slice(&self.sculpt_lanes[g * segs..(g + 1) * segs]);
            }
        }
        for (k, &g) in guides.iter().enumerate() {
            self.store_sculpt(g as usize, &points[k * per..(k + 1) * per])?;
        }
        for (g, &at) in delta_at.iter().enumerate() {
            if at != u32::MAX {
                let d = &mut delta[at as usize * segs..(at as usize + 1) * segs];
                for (d, e) in d
                    .iter_mut()
                    .zip(&self.sculpt_lanes[g * segs..(g + 1) * segs])
                {
                    *d = [e[0] - d[0], e[1] - d[1], e[2] - d[2], e[3] - d[3]];
                }
            }
        }
        let rows = self.rows_of(guides);
        // Roots not refreshed since the last tracked frame are made in full.
        let (stale, drag): (Vec<u32>, Vec<u32>) =
            rows.iter().partition(|&&r| self.stale[r as usize]);
        self.refresh_rows(&stale);
        let Weights::Surface(s) = &self.weights else {
            unreachable!("kernel weights took set_sculpts above");
        };
        for &r in &drag {
            let r = r as usize;
            let row = &mut self.sculpt_at_sim[r * segs..(r + 1) * segs];
            accumulate_changes(row, &s.influences, r, &delta_at, &delta);
            self.drifted[r] = true;
        }
        Ok(rows)
    }

    /// The sim roots that [`Self::drag_sculpts`] left off the exact
    /// interpolation, refreshed in full now (the bits of a full update).
    /// Returns those whose interpolation changed by it (sorted), for the
    /// caller to move again; the others already hold the exact bits.
    pub fn settle(&mut self) -> Vec<u32> {
        let segs = self.segs;
        let mut buf = vec![[0.0; 4]; segs];
        let mut rows = Vec::new();
        for r in 0..self.drifted.len() {
            if !std::mem::take(&mut self.drifted[r]) {
                continue;
            }
            // Never stale: a drag refreshes a stale root in full, unmarked.
            self.interpolate_row(&self.sculpt_lanes, r, &mut buf);
            let row = &mut self.sculpt_at_sim[r * segs..(r + 1) * segs];
            if row
                .iter()
                .zip(&buf)
                .any(|(a, b)| a.map(f32::to_bits) != b.map(f32::to_bits))
            {
                row.copy_from_slice(&buf);
                rows.push(r as u32);
            }
        }
        rows
    }

    /// Checks a batch of sculpts (lengths, indices, finite points); returns
    /// the floats per style guide.
    fn check_sculpts(&self, guides: &[u32], points: &[f32]) -> Result<usize, GroomError> {
        let per = 3 * self.points;
        if points.len() != guides.len() * per {
            return Err(GroomError::LengthMismatch {
                what: "sculpt points (xyz per point of each style guide)",
                expected: guides.len() * per,
                got: points.len(),
            });
        }
        if let Some(&g) = guides.iter().find(|&&g| g as usize >= self.style.len()) {
            return Err(GroomError::InvalidParameter {
                name: "style guide",
                value: g as f64,
                expected: "an index of the layer's style guides",
            });
        }
        // Checked for the whole batch before any is stored, so a refused
        // batch changes nothing.
        if let Some(k) = points.iter().position(|x| !x.is_finite()) {
            return Err(GroomError::InvalidParameter {
                name: "sculpt point",
                value: (k / 3) as f64,
                expected: "finite coordinates",
            });
        }
        Ok(per)
    }

    /// The sim roots that style guides `guides` influence (sorted, once each).
    fn rows_of(&self, guides: &[u32]) -> Vec<u32> {
        let mut hit = vec![false; self.sim_count()];
        for &g in guides {
            for &r in &self.inverse[g as usize] {
                hit[r as usize] = true;
            }
        }
        (0..hit.len() as u32).filter(|&r| hit[r as usize]).collect()
    }

    /// Sets the sculpted shape of style guide `g` (`points` xyz, world space).
    /// Returns the sim roots whose result changes (sorted).
    pub fn set_sculpt(&mut self, g: usize, points: &[f32]) -> Result<Vec<u32>, GroomError> {
        self.store_sculpt(g, points)?;
        let rows = self.inverse[g].clone();
        self.refresh_rows(&rows);
        Ok(rows)
    }

    /// Validates, resamples and encodes one sculpt without refreshing the sim roots.
    pub(super) fn store_sculpt(&mut self, g: usize, points: &[f32]) -> Result<(), GroomError> {
        if g >= self.style.len() {
            return Err(GroomError::InvalidParameter {
                name: "style guide",
                value: g as f64,
                expected: "an index of the layer's style guides",
            });
        }
        if points.len() % 3 != 0 || points.len() / 3 < 2 || points.iter().any(|x| !x.is_finite()) {
            return Err(GroomError::InvalidParameter {
                name: "sculpt points",
                value: points.len() as f64,
                expected: "at least 2 finite xyz points",
            });
        }
        let pts: Vec<DVec3> = points
            .chunks_exact(3)
            .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
            .collect();
        // A sculpt given with another point count is resampled by arc length
        // (a no-op when the count matches, §5.1 step 1).
        let pts = resample(&pts, self.points);
        self.sculpt_pts[g * self.points..(g + 1) * self.points].copy_from_slice(&pts);
        if self.mode == Mode::Post {
            self.capture_transform(g);
        }
        self.encode_sculpt(g);
        Ok(())
    }

    /// Encodes style guide `g`'s sculpt re-parametrised to its rest's
    /// spacing ([`along_rest`]). Channel 3 of a sculpt encoding holds the
    /// segment's log length ratio `ln(ℓ_sculpt / ℓ_rest)` (0 where unchanged),
    /// the length channel; a rest encoding's holds `ℓ_rest`.
    pub(super) fn encode_sculpt(&mut self, g: usize) {
        let range = g * self.points..(g + 1) * self.points;
        let q = along_rest(&self.rest_pts[range.clone()], &self.sculpt_pts[range]);
        let mut enc = vec![[0.0; 4]; self.segs];
        self.encode_curve(g, &q, &mut enc);
        let rest = &self.rest_enc[g * self.segs..(g + 1) * self.segs];
        for (e, a) in enc.iter_mut().zip(rest) {
            e[3] = if e[3] == a[3] || !(e[3] > 0.0 && a[3] > 0.0) {
                0.0
            } else {
                (e[3] / a[3]).ln()
            };
        }
        put(
            &mut self.sculpt_enc,
            &mut self.sculpt_lanes,
            self.segs,
            g,
            enc,
        );
    }

    /// Recomputes the interpolated sculpt at the given sim roots from all
    /// their influences (same order as the rest: identical data ⇒ identical bits).
    pub(super) fn refresh_rows(&mut self, rows: &[u32]) {
        let mut buf = vec![[0.0; 4]; self.segs];
        for &r in rows {
            let r = r as usize;
            if self.stale[r] {
                self.interpolate_row(&self.rest_lanes, r, &mut buf);
                self.rest_at_sim[r * self.segs..(r + 1) * self.segs].copy_from_slice(&buf);
                self.stale[r] = false;
            }
            self.interpolate_row(&self.sculpt_lanes, r, &mut buf);
            self.sculpt_at_sim[r * self.segs..(r + 1) * self.segs].copy_from_slice(&buf);
            self.drifted[r] = false;
        }
    }

    /// Post-simulation mode: stores style guide `g`'s sculpt as per-segment
    /// rotation and scale relative to its rest (in its root frame).
    pub(super) fn capture_transform(&mut self, g: usize) {
        let f = self.style_frame(g);
        // Point by point as given: tracking re-derives the style guide's own
        // points exactly (the mover reads them along the rest's spacing).
        for j in 0..self.segs {
            let a = f.to_local(
                self.rest_pts[g * self.points + j + 1] - self.rest_pts[g * self.points + j],
            );
            let b = f.to_local(
                self.sculpt_pts[g * self.points + j + 1] - self.sculpt_pts[g * self.points + j],
            );
            let (la, lb) = (a.length(), b.length());
            self.transforms[g * self.segs + j] =
                if la > 1e-6 * self.mean_seg && lb > 1e-6 * self.mean_seg {
                    SegTransform {
                        r: upref_rotation(a / la, b / lb),
                        s: lb / la,
                    }
                } else {
                    SegTransform {
                        r: DMat3::IDENTITY,
                        s: 1.0,
                    }
                };
        }
    }

    /// Whether style guide `g` carries a post-simulation sculpt (a stored
    /// transform other than the identity).
    pub(super) fn is_sculpted(&self, g: usize) -> bool {
        self.transforms[g * self.segs..(g + 1) * self.segs]
            .iter()
            .any(|t| t.s != 1.0 || t.r != DMat3::IDENTITY)
    }

    /// Resets every sculpt to the rest shape.
    pub fn reset_sculpt(&mut self) {
        self.sculpt_pts.copy_from_slice(&self.rest_pts);
        self.sculpt_enc = unsculpted(&self.rest_enc);
        self.sculpt_lanes = unsculpted(&self.rest_lanes);
        self.sculpt_at_sim = unsculpted(&self.rest_at_sim);
        self.drifted.iter_mut().for_each(|d| *d = false);
        self.transforms.iter_mut().for_each(|t| {
            *t = SegTransform {
                r: DMat3::IDENTITY,
                s: 1.0,
            }
        });
    }

    /// Decodes the interpolated rest and sculpted curves at any scalp point
    /// `(fan triangle, u, v)` (surface mover only; `None` outside the layer's
    /// domain): per segment `d = Re ζ t1 + Im ζ t2 + η n`, rescaled to the
    /// interpolated length, accumulated from the point.
    pub fn interpolated_at(
        &self,
        scalp: &crate::mesh::PolyMesh,
        triangle: usize,
        u: f64,
        v: f64,
    ) -> Option<(Vec<DVec3>, Vec<DVec3>)> {
        let Weights::Surface(s) = &self.weights else {
            return None;
        };
        let (fr, w) = s.weights_at(scalp, triangle, u, v)?;
        let p0 = scalp.triangle_point(triangle, u, v);
        let decode = |enc: &[Enc], sculpt: bool| {
            let mut pts = vec![p0];
            for j in 0..self.segs {
                let mut acc = [0.0f64; 4];
                for &(g, wg, om) in &w {
                    let k = g as usize * self.segs + j;
                    let e = enc[k];
                    let z = om * c64::new(e[0], e[1]);
                    acc[0] += z.re;
                    acc[1] += z.im;
                    acc[2] += wg * e[2];
                    // A sculpt's channel 3 is its log length ratio to the rest.
                    let len = if sculpt {
                        self.rest_enc[k][3] * e[3].exp()
                    } else {
                        e[3]
                    };
                    acc[3] += wg * len;
                }
                let mut d = fr.to_world(DVec3::new(acc[0], acc[1], acc[2]));
                let l = d.length();
                if self.length_channel && l > 1e-12 * acc[3].abs().max(f64::MIN_POSITIVE) {
                    d *= acc[3].max(0.0) / l;
                }
                let last = pts[pts.len() - 1];
                pts.push(last + d);
            }
            pts
        };
        Some((
            decode(&self.rest_enc, false),
            decode(&self.sculpt_enc, true),
        ))
    }

    /// The sculpted points of style guide `g`.
    /// Sculpts every style guide as the shape `points` gives its source sim
    /// guide (a moved result in the layer's curve layout `offsets`),
    /// resampled to the style guides' point count; returns the sim guides
    /// to refresh. Carries a sculpt to a new style-guide set: the old
    /// mover's result at the new style guides' roots is its own field there
    /// (invariant I2 makes the result at a style guide its sculpt).
    pub fn sculpt_from(&mut self, offsets: &[u32], points: &[f32]) -> Result<Vec<u32>, GroomError> {
        let n = offsets.len().saturating_sub(1);
        let end = offsets.last().copied().unwrap_or(0) as usize;
        if points.len() != 3 * end {
            return Err(GroomError::LengthMismatch {
                what: "moved points (the layer's curve layout)",
                expected: 3 * end,
                got: points.len(),
            });
        }
        let mut flat = Vec::with_capacity(3 * self.points * self.style.len());
        for &s in &self.style {
            let s = s as usize;
            if s >= n {
                return Err(GroomError::InvalidParameter {
                    name: "style guide source",
                    value: s as f64,
                    expected: "a sim guide of the layer",
                });
            }
            let (a, b) = (offsets[s] as usize, offsets[s + 1] as usize);
            let curve: Vec<DVec3> = points[3 * a..3 * b]
                .chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
                .collect();
            for q in resample(&curve, self.points) {
                flat.extend([q.x as f32, q.y as f32, q.z as f32]);
            }
        }
        let all: Vec<u32> = (0..self.style.len() as u32).collect();
        self.set_sculpts(&all, &flat)
    }
}

/// `out[j] += (Ω·ζ_j, W η_j, |W| ℓ_j)` for one influence, `Ω = or + i·oi`.
/// Channel 3 sums lengths with `|W|`: the size the interpolated vector would
/// have if no influence cancelled another (the cancellation test).
///
/// One `f32x4` per segment ([`lanes::F4`]: wasm `simd128` in the app, the
/// same lane arithmetic on four `f32`s natively, so `cargo test` runs the
/// kernel's logic as the app ships it): `out + (v·e + u·ẽ)` with
/// `v = (Re Ω, Re Ω, W, |W|)`, `u = (−Im Ω, Im Ω, 0, 0)` and
/// `ẽ = (e₁, e₀, −0, −0)`, whose last two lanes add `−0` (which leaves every
/// value as it is). The same products and sums as [`accumulate_scalar`] (no
/// FMA): the two agree bit for bit (a test holds them to it). The sums are
/// `f32` (the interpolated encodings are read as `f64` by the segment
/// transforms): four lanes to a vector and half the bytes per segment where
/// `f64x2` took two vectors, 1.5× faster in wasm on the demo's full
/// interpolation (BENCHMARKS.md), and the points they move are `f32`.
/// `wide` was tried first for the `f64` kernel: its lane construction cost
/// the post-simulation frame 13 % in wasm, so the lane primitives are
/// written out here, one line each.
#[inline(always)]
pub(super) fn accumulate(out: &mut [Lane], src: &[Lane], or: f64, oi: f64, w: f64) {
    use lanes::F4;
    let (v, u) = F4::weights(or, oi, w);
    for (o, e) in out.iter_mut().zip(src) {
        let e = F4::load(e);
        *o = F4::load(o).add(v.mul(e).add(u.mul(e.swap01()))).store();
    }
}

/// [`accumulate`] of two influences in one pass over `out`: each element
/// gets the first's terms and then the second's, the same operations in the
/// same order as two calls (so the same bits), with `out` loaded and stored
/// once for both.
#[inline(always)]
pub(super) fn accumulate2(
    out: &mut [Lane],
    a: &[Lane],
    (ar, ai, aw): (f64, f64, f64),
    b: &[Lane],
    (br, bi, bw): (f64, f64, f64),
) {
    use lanes::F4;
    let (va, ua) = F4::weights(ar, ai, aw);
    let (vb, ub) = F4::weights(br, bi, bw);
    for ((o, ea), eb) in out.iter_mut().zip(a).zip(b) {
        let (ea, eb) = (F4::load(ea), F4::load(eb));
        *o = F4::load(o)
            .add(va.mul(ea).add(ua.mul(ea.swap01())))
            .add(vb.mul(eb).add(ub.mul(eb.swap01())))
            .store();
    }
}

/// Adds to sim root `r`'s interpolated row `out` the changed style guides'
/// terms, `Σ Ω Δ_g` over the root's influences: `delta_at[g]` is style guide
/// `g`'s place in `delta` (rows as long as `out`), `u32::MAX` for none. The
/// influences in the row's order, as a full interpolation takes them.
///
/// The changed influences are paired as they come (the pairs
/// [`accumulate_all`] would make of them): through a filtering iterator,
/// wasm called the filter once per influence instead of inlining it (a fifth
/// of a whole-groom post-simulation frame, profiled).
pub(super) fn accumulate_changes(
    out: &mut [Lane],
    inf: &crate::interpolation::Influences,
    r: usize,
    delta_at: &[u32],
    delta: &[Lane],
) {
    let n = out.len();
    let mut pending: Option<(usize, (f64, f64, f64))> = None;
    for k in inf.row(r) {
        let at = delta_at[inf.style[k] as usize];
        if at == u32::MAX {
            continue;
        }
        let (at, w) = (at as usize, (inf.omega[k].re, inf.omega[k].im, inf.w[k]));
        match pending.take() {
            None => pending = Some((at, w)),
            Some((first, wf)) => accumulate2(
                out,
                &delta[first * n..(first + 1) * n],
                wf,
                &delta[at * n..(at + 1) * n],
                w,
            ),
        }
    }
    if let Some((at, (or, oi, w))) = pending {
        accumulate(out, &delta[at * n..(at + 1) * n], or, oi, w);
    }
}

/// `Σ_k` [`accumulate`] over the influences `(source, (Re Ω, Im Ω, W))` in
/// order, two per pass ([`accumulate2`]): the same bits as one call each.
#[inline(always)]
pub(super) fn accumulate_all<'a>(
    out: &mut [Lane],
    mut influences: impl Iterator<Item = (&'a [Lane], (f64, f64, f64))>,
) {
    while let Some((a, wa)) = influences.next() {
        match influences.next() {
            Some((b, wb)) => accumulate2(out, a, wa, b, wb),
            None => accumulate(out, a, wa.0, wa.1, wa.2),
        }
    }
}

/// An encoding's interpolation lanes (rounded to `f32`).
#[inline]
pub(super) fn lane(e: &Enc) -> Lane {
    [e[0] as f32, e[1] as f32, e[2] as f32, e[3] as f32]
}

/// Writes style guide `g`'s encoding (`segs` segments of `enc`) into `encs`
/// and its interpolation lanes into `lanes`, so the two are always kept alike.
pub(super) fn put(
    encs: &mut [Enc],
    lanes: &mut [Lane],
    segs: usize,
    g: usize,
    enc: impl IntoIterator<Item = Enc>,
) {
    let at = g * segs..(g + 1) * segs;
    for ((x, l), e) in encs[at.clone()].iter_mut().zip(&mut lanes[at]).zip(enc) {
        *x = e;
        *l = lane(&e);
    }
}

/// An interpolated encoding, for the segment transforms (exact: `f32` to `f64`).
#[inline]
pub(super) fn wide(e: &Lane) -> Enc {
    [e[0] as f64, e[1] as f64, e[2] as f64, e[3] as f64]
}

/// Four `f32` lanes: `simd128` in the wasm build, four `f32`s elsewhere
/// (the same IEEE operation per lane either way).
mod lanes {
    use super::Lane;

    /// An influence's two multipliers: `(Re Ω, Re Ω, W, |W|)` and `(−Im Ω, Im Ω, 0, 0)`.
    macro_rules! weights {
        () => {
            #[inline(always)]
            pub fn weights(or: f64, oi: f64, w: f64) -> (Self, Self) {
                let (or, oi, w) = (or as f32, oi as f32, w as f32);
                (
                    Self::new([or, or, w, w.abs()]),
                    Self::new([-oi, oi, 0.0, 0.0]),
                )
            }
        };
    }

    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    mod imp {
        use super::Lane;
        use core::arch::wasm32::*;

        #[derive(Clone, Copy)]
        pub struct F4(v128);

        impl F4 {
            weights!();
            #[inline(always)]
            pub fn new(a: Lane) -> Self {
                F4(f32x4(a[0], a[1], a[2], a[3]))
            }
            #[inline(always)]
            pub fn load(a: &Lane) -> Self {
                // SAFETY: a `[f32; 4]` is 16 readable bytes; `v128_load` has no alignment requirement.
                F4(unsafe { v128_load(a.as_ptr() as *const v128) })
            }
            #[inline(always)]
            pub fn store(self) -> Lane {
                let mut out = [0.0f32; 4];
                // SAFETY: 16 writable bytes; `v128_store` has no alignment requirement.
                unsafe { v128_store(out.as_mut_ptr() as *mut v128, self.0) };
                out
            }
            #[inline(always)]
            pub fn add(self, o: Self) -> Self {
                F4(f32x4_add(self.0, o.0))
            }
            #[inline(always)]
            pub fn mul(self, o: Self) -> Self {
                F4(f32x4_mul(self.0, o.0))
            }
            /// `(x₁, x₀, −0, −0)`.
            #[inline(always)]
            pub fn swap01(self) -> Self {
                F4(i32x4_shuffle::<1, 0, 6, 7>(self.0, f32x4_splat(-0.0)))
            }
        }
    }

    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    mod imp {
        use super::Lane;

        #[derive(Clone, Copy)]
        pub struct F4(Lane);

        impl F4 {
            weights!();
            #[inline(always)]
            pub fn new(a: Lane) -> Self {
                F4(a)
            }
            #[inline(always)]
            pub fn load(a: &Lane) -> Self {
                F4(*a)
            }
            #[inline(always)]
            pub fn store(self) -> Lane {
                self.0
            }
            #[inline(always)]
            pub fn add(self, o: Self) -> Self {
                F4(std::array::from_fn(|k| self.0[k] + o.0[k]))
            }
            #[inline(always)]
            pub fn mul(self, o: Self) -> Self {
                F4(std::array::from_fn(|k| self.0[k] * o.0[k]))
            }
            /// `(x₁, x₀, −0, −0)`.
            #[inline(always)]
            pub fn swap01(self) -> Self {
                F4([self.0[1], self.0[0], -0.0, -0.0])
            }
        }
    }

    pub use imp::F4;
}

/// [`accumulate`] written out per channel: the reference it is tested against.
#[cfg(test)]
pub(super) fn accumulate_scalar(out: &mut [Lane], src: &[Lane], or: f64, oi: f64, w: f64) {
    let (or, oi, w) = (or as f32, oi as f32, w as f32);
    for (o, e) in out.iter_mut().zip(src) {
        o[0] += or * e[0] - oi * e[1];
        o[1] += or * e[1] + oi * e[0];
        o[2] += w * e[2];
        o[3] += w.abs() * e[3];
    }
}

/// Maps sim-guide segment `i` (of `nseg`) to interpolated segment
/// `j = min(J−1, ⌊u_i J⌋)` by normalised arc-length midpoint; identity when
/// the counts agree.
pub(super) fn segment_map(
    nseg: usize,
    segs: usize,
    out: &mut Vec<usize>,
    pts: impl Iterator<Item = DVec3>,
) {
    out.clear();
    if nseg == segs {
        out.extend(0..segs);
        return;
    }
    let p: Vec<DVec3> = pts.collect();
    let lens: Vec<f64> = p.windows(2).map(|w| w[1].distance(w[0])).collect();
    let total: f64 = lens.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut acc = 0.0;
    for l in &lens {
        let mid = (acc + 0.5 * l) / total;
        acc += l;
        out.push(((mid * segs as f64) as usize).min(segs - 1));
    }
}

#[cfg(test)]
mod kernel_tests {
    use super::*;
    use crate::rng::Rng;

    /// A value of every kind the kernel must keep exact: zeros of both signs, subnormal-sized and huge.
    fn wild(r: &mut Rng) -> f64 {
        match r.next_u64() % 8 {
            0 => 0.0,
            1 => -0.0,
            2 => r.normal() * 1e-300,
            3 => r.normal() * 1e300,
            _ => r.normal(),
        }
    }

    /// `n` encoded segments of wild values (as `f32`: huge ones overflow, tiny ones flush).
    fn row(r: &mut Rng, n: usize) -> Vec<Lane> {
        (0..n)
            .map(|_| std::array::from_fn(|_| wild_f32(r)))
            .collect()
    }

    /// A value of every kind in `f32`'s range: zeros of both signs, subnormal and near overflow.
    fn wild_f32(r: &mut Rng) -> f32 {
        match r.next_u64() % 8 {
            0 => 0.0,
            1 => -0.0,
            2 => (r.normal() * 1e-40) as f32,
            3 => (r.normal() * 1e37) as f32,
            _ => r.normal() as f32,
        }
    }

    /// Every channel the same bits (any NaN matching any NaN).
    fn assert_same_bits(a: &[Lane], b: &[Lane], what: &str) {
        for (x, y) in a.iter().zip(b) {
            for k in 0..4 {
                assert!(
                    x[k].to_bits() == y[k].to_bits() || (x[k].is_nan() && y[k].is_nan()),
                    "{what}: {x:?} vs {y:?}"
                );
            }
        }
    }

    #[test]
    fn the_lane_kernel_agrees_with_the_scalar_reference_bit_for_bit() {
        let mut r = Rng::new(21);
        for _ in 0..200 {
            let n = 1 + (r.next_u64() % 40) as usize;
            let src = row(&mut r, n);
            let start = row(&mut r, n);
            let (or, oi, w) = (wild(&mut r), wild(&mut r), wild(&mut r));
            let (mut a, mut b) = (start.clone(), start);
            for _ in 0..3 {
                accumulate(&mut a, &src, or, oi, w);
                accumulate_scalar(&mut b, &src, or, oi, w);
            }
            assert_same_bits(&a, &b, "one influence");
        }
    }

    #[test]
    fn influences_two_per_pass_give_the_bits_of_one_pass_each() {
        let mut r = Rng::new(22);
        for _ in 0..200 {
            let n = 1 + (r.next_u64() % 40) as usize;
            let m = (r.next_u64() % 7) as usize;
            let srcs: Vec<Vec<Lane>> = (0..m).map(|_| row(&mut r, n)).collect();
            let ws: Vec<(f64, f64, f64)> = (0..m)
                .map(|_| (wild(&mut r), wild(&mut r), wild(&mut r)))
                .collect();
            let start = row(&mut r, n);
            let (mut a, mut b) = (start.clone(), start);
            accumulate_all(
                &mut a,
                srcs.iter().map(|s| s.as_slice()).zip(ws.iter().copied()),
            );
            for (s, w) in srcs.iter().zip(&ws) {
                accumulate_scalar(&mut b, s, w.0, w.1, w.2);
            }
            assert_same_bits(&a, &b, &format!("{m} influences"));
        }
    }

    #[test]
    fn changed_influences_picked_in_batches_give_the_bits_of_one_pass() {
        let mut r = Rng::new(23);
        for case in 0..60 {
            let n = 1 + (r.next_u64() % 12) as usize;
            let m = 1 + (r.next_u64() % 9) as usize; // style guides
            let count = (case % 4) * 30 + (r.next_u64() % 20) as usize; // up to 109 influences
            let inf = crate::interpolation::Influences {
                offsets: vec![0, count as u32],
                style: (0..count)
                    .map(|_| (r.next_u64() % m as u64) as u32)
                    .collect(),
                w: (0..count).map(|_| wild(&mut r)).collect(),
                omega: (0..count)
                    .map(|_| c64::new(wild(&mut r), wild(&mut r)))
                    .collect(),
            };
            let mut delta_at = vec![u32::MAX; m];
            let mut delta = Vec::new();
            for (g, at) in delta_at.iter_mut().enumerate() {
                if g == 0 || r.next_u64() % 3 != 0 {
                    *at = (delta.len() / n) as u32;
                    delta.extend(row(&mut r, n));
                }
            }
            let start = row(&mut r, n);
            let (mut a, mut b) = (start.clone(), start);
            accumulate_changes(&mut a, &inf, 0, &delta_at, &delta);
            for k in inf.row(0) {
                let at = delta_at[inf.style[k] as usize];
                if at != u32::MAX {
                    let src = &delta[at as usize * n..(at as usize + 1) * n];
                    accumulate_scalar(&mut b, src, inf.omega[k].re, inf.omega[k].im, inf.w[k]);
                }
            }
            assert_same_bits(&a, &b, &format!("{count} influences"));
        }
    }
}
