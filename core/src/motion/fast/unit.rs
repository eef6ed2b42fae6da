//! The certificates of one unit (a move or a hold) against one obstacle.

use super::{At32, Face32, Fast, SLICE_S32, Verdict, get};

/// One obstacle's faces at one decision, for the certificates of one move.
struct Faces<'a> {
    faces: &'a [Face32],
    /// [`Fast::faces_at`]'s values.
    values: &'a [f32],
    step: (f32, f32),
    e: f32,
}

impl Faces<'_> {
    #[inline]
    fn alpha(&self, p: &Face32) -> f32 {
        p.c[0] + self.step.0 * p.c[1] + self.step.1 * p.c[2]
    }

    /// Whether the parameter rectangle `s × tau` lies outside one face grown by `m`, by
    /// more than `E`.
    #[inline(never)]
    fn outside(&self, s: [f32; 2], tau: [f32; 2], m: f32) -> bool {
        self.faces.iter().zip(self.values).any(|(p, &v)| {
            let a = self.alpha(p);
            let lo = (a * s[0]).min(a * s[1]) + (p.beta * tau[0]).min(p.beta * tau[1]);
            lo + v - m > self.e
        })
    }

    /// Whether the move's end at relative time `tau` lies inside every face grown by `m`,
    /// by more than `E`.
    fn end_inside(&self, tau: f32, m: f32) -> bool {
        !self.values.is_empty()
            && self
                .faces
                .iter()
                .zip(self.values)
                .all(|(p, &v)| self.alpha(p) + p.beta * tau + v - m < -self.e)
    }
}

impl<const M: usize, const F: usize> Fast<M, F> {
    /// What the exact test would say of obstacle `i` and the move of window step `(dj, dk)`
    /// departing at `d`'s `τ0`, taking `dur` and resting to `buckets` buckets after its
    /// departure, when the certificates can tell. `values` is [`Fast::faces_at`]'s. Not
    /// inlined, nor is its rectangle test: one copy (the firmware's flash).
    #[inline(never)]
    pub(in crate::motion) fn move_verdict(
        &self,
        i: usize,
        d: &At32,
        values: &[f32],
        step: (i32, i32),
        buckets: u32,
        dur: f32,
    ) -> Verdict {
        let Some(faces) = self.faces.get(i) else {
            return Verdict::Unsure;
        };
        let faces = Faces {
            faces,
            values,
            step: (step.0 as f32, step.1 as f32),
            e: self.error(i, d),
        };
        let tau_end = d.tau0 + buckets as f32 * d.quantum;
        let guard = |tau: f32| d.growth * (tau - d.base).max(0.0);
        let m_end = guard(tau_end);
        // The whole rectangle outside one face.
        if faces.outside([0.0, 1.0], [d.tau0, tau_end], m_end) {
            return Verdict::Clear;
        }
        // The end at rest inside every face: a corner of the whole rectangle and of the
        // last slice, which the exact clip keeps; and inside the grown box, which the exact
        // test's box pre-test checks first (a face-grown solid can reach past it).
        if faces.end_inside(tau_end, m_end) && self.end_in_box(i, d, step, tau_end, m_end) {
            return Verdict::Hit;
        }
        // Every time slice outside one face.
        let mut t0 = d.tau0;
        for (k, s) in SLICE_S32.windows(2).enumerate() {
            let t1 = if k == 3 {
                tau_end
            } else {
                d.tau0 + dur * ((k + 1) as f32) * 0.25
            };
            let (Some(&s0), Some(&s1)) = (s.first(), s.last()) else {
                return Verdict::Unsure;
            };
            if !faces.outside([s0, s1], [t0, t1], guard(t1)) {
                return Verdict::Unsure;
            }
            t0 = t1;
        }
        Verdict::Clear
    }

    /// Whether the end of the move of window step `step` from `d`'s point lies inside
    /// obstacle `i`'s box at relative time `tau` grown by `m`, by more than `E`.
    fn end_in_box(&self, i: usize, d: &At32, step: (i32, i32), tau: f32, m: f32) -> bool {
        let Some([lo, hi, s, w]) = self.motion(i) else {
            return false;
        };
        let e = self.error(i, d);
        let (dj, dk) = (step.0 as f32, step.1 as f32);
        let [e0, e1, e2] = &self.axes;
        (0..3).all(|x| {
            let b = get(&d.a, x) + get(e0, x) + dj * get(e1, x) + dk * get(e2, x);
            let at = get(s, x) + get(w, x) * tau;
            b > get(lo, x) + at - m + e && b < get(hi, x) + at + m - e
        })
    }

    /// Whether one face of obstacle `i` certainly separates a hold at `d`'s point over
    /// `[τ0, τ1]` from it.
    pub(in crate::motion) fn hold_clear(&self, i: usize, d: &At32, values: &[f32]) -> bool {
        let Some(faces) = self.faces.get(i) else {
            return false;
        };
        let m = d.growth * (d.tau1 - d.base).max(0.0);
        let e = self.error(i, d);
        faces.iter().zip(values).any(|(p, &v)| {
            let v = (p.beta * d.tau0).min(p.beta * d.tau1) + v - m;
            v > e
        })
    }
}
