//! An intrinsic triangulation: triangles known only by their corner vertices and edge lengths,
//! glued along half-edges (`twin`), with edge flips to the intrinsic Delaunay triangulation
//! (Sharp and Crane 2020, §4; Fisher et al. 2007). Gluings may be anything a closed surface can
//! have — a triangle glued to its own other copy, several edges between the same two vertices,
//! an edge from a vertex to itself — which is what the tufted cover of a non-manifold mesh needs.

/// Half-edge `3 t + k` of triangle `t` runs from `vertices[t][k]` to `vertices[t][(k + 1) % 3]`.
#[derive(Clone, Debug, PartialEq)]
pub struct IntrinsicMesh {
    /// The corner vertices of each triangle, counter-clockwise.
    pub vertices: Vec<[usize; 3]>,
    /// The length of each half-edge (both half-edges of an edge have the same).
    pub lengths: Vec<f64>,
    /// The half-edge each half-edge is glued to (every half-edge has one: a closed surface).
    pub twin: Vec<usize>,
}

/// Edges whose cotan weight is below `-DELAUNAY_TOLERANCE` are flipped.
const DELAUNAY_TOLERANCE: f64 = 1e-9;

/// The next half-edge around the same triangle.
fn next(h: usize) -> usize {
    h - h % 3 + (h + 1) % 3
}

/// The previous half-edge around the same triangle.
fn prev(h: usize) -> usize {
    h - h % 3 + (h + 2) % 3
}

impl IntrinsicMesh {
    /// The vertex half-edge `h` starts at.
    pub fn tail(&self, h: usize) -> usize {
        self.vertices[h / 3][h % 3]
    }

    /// The vertex half-edge `h` ends at.
    pub fn head(&self, h: usize) -> usize {
        self.vertices[h / 3][(h + 1) % 3]
    }

    /// The area of triangle `t` (Heron's formula, in the stable form of Kahan; 0 for a triangle
    /// that breaks the triangle inequality).
    pub fn area(&self, t: usize) -> f64 {
        let mut l = [
            self.lengths[3 * t],
            self.lengths[3 * t + 1],
            self.lengths[3 * t + 2],
        ];
        l.sort_by(|x, y| y.total_cmp(x));
        let [a, b, c] = l;
        let s = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
        0.25 * s.max(0.0).sqrt()
    }

    /// The cotangent of the angle opposite half-edge `h` in its triangle.
    pub fn cot_opposite(&self, h: usize) -> f64 {
        let a = self.lengths[h];
        let b = self.lengths[next(h)];
        let c = self.lengths[prev(h)];
        let area = self.area(h / 3);
        if area <= 0.0 {
            return 0.0;
        }
        (b * b + c * c - a * a) / (4.0 * area)
    }

    /// Half the sum of the cotangents opposite the edge of `h` (the cotan-Laplacian weight).
    pub fn cotan_weight(&self, h: usize) -> f64 {
        0.5 * (self.cot_opposite(h) + self.cot_opposite(self.twin[h]))
    }

    /// Flips edges until every edge is Delaunay (opposite angles summing to at most π). Returns
    /// the number of flips. The flip count is capped (a guard against rounding cycling forever).
    pub fn flip_to_delaunay(&mut self) -> usize {
        let mut queued = vec![true; self.lengths.len()];
        let mut stack: Vec<usize> = (0..self.lengths.len())
            .filter(|&h| h < self.twin[h])
            .collect();
        let cap = 50 * self.lengths.len() + 1000;
        let mut flips = 0;
        while let Some(h) = stack.pop() {
            queued[h] = false;
            queued[self.twin[h]] = false;
            if flips >= cap || self.cotan_weight(h) >= -DELAUNAY_TOLERANCE {
                continue;
            }
            if let Some(outer) = self.flip(h) {
                flips += 1;
                for o in outer {
                    if !queued[o] {
                        queued[o] = true;
                        queued[self.twin[o]] = true;
                        stack.push(o);
                    }
                }
            }
        }
        flips
    }

    /// Flips the edge of half-edge `h`: the two triangles `(p, q, r)` and `(q, p, s)` become
    /// `(s, q, r)` and `(r, p, s)`, the new edge `r–s` as long as the quad laid out flat says.
    /// Returns the four outer half-edges, or `None` (nothing changed) when the edge has the same
    /// triangle on both sides or the new triangles would not be valid.
    fn flip(&mut self, h: usize) -> Option<[usize; 4]> {
        let g = self.twin[h];
        let (a, b) = (h / 3, g / 3);
        if a == b {
            return None;
        }
        let (p, q, r, s) = (
            self.tail(h),
            self.head(h),
            self.tail(prev(h)),
            self.tail(prev(g)),
        );
        let length = self.flipped_length(h)?;
        // The outer half-edges and where they go: (old, new).
        let moves = [
            (prev(g), 3 * a),
            (next(h), 3 * a + 1),
            (prev(h), 3 * b),
            (next(g), 3 * b + 1),
        ];
        let old_twin = moves.map(|(o, _)| self.twin[o]);
        let old_length = moves.map(|(o, _)| self.lengths[o]);
        self.vertices[a] = [s, q, r];
        self.vertices[b] = [r, p, s];
        for (k, &(_, new)) in moves.iter().enumerate() {
            let t = old_twin[k];
            let t = moves.iter().find(|(o, _)| *o == t).map_or(t, |&(_, n)| n);
            self.twin[new] = t;
            self.twin[t] = new;
            self.lengths[new] = old_length[k];
        }
        self.twin[3 * a + 2] = 3 * b + 2;
        self.twin[3 * b + 2] = 3 * a + 2;
        self.lengths[3 * a + 2] = length;
        self.lengths[3 * b + 2] = length;
        Some(moves.map(|(_, new)| new))
    }

    /// The length of the other diagonal of the quad around the edge of `h`, laid out in the
    /// plane: `p` at the origin, `q` on +x, `r` above and `s` below. `None` when a new triangle
    /// would break the triangle inequality.
    fn flipped_length(&self, h: usize) -> Option<f64> {
        let g = self.twin[h];
        let l_pq = self.lengths[h];
        let (l_qr, l_rp) = (self.lengths[next(h)], self.lengths[prev(h)]);
        let (l_ps, l_sq) = (self.lengths[next(g)], self.lengths[prev(g)]);
        let r = layout(l_pq, l_rp, l_qr);
        let s = layout(l_pq, l_ps, l_sq);
        let length = ((r[0] - s[0]).powi(2) + (r[1] + s[1]).powi(2)).sqrt();
        let valid = |x: f64, y: f64, z: f64| x < y + z && y < x + z && z < x + y;
        (length.is_finite()
            && length > 0.0
            && valid(length, l_sq, l_qr)
            && valid(length, l_rp, l_ps))
        .then_some(length)
    }
}

/// The point at distance `from_origin` from (0, 0) and `from_x` from (`base`, 0), above the x axis.
fn layout(base: f64, from_origin: f64, from_x: f64) -> [f64; 2] {
    let x = (base * base + from_origin * from_origin - from_x * from_x) / (2.0 * base);
    let y = (from_origin * from_origin - x * x).max(0.0).sqrt();
    [x, y]
}
