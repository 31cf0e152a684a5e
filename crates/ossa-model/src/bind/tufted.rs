//! The tufted cover of a triangle mesh (Sharp and Crane 2020, §4.2): two copies of every
//! triangle, one per side, glued around each edge in the order the triangles stand around it, so
//! that any mesh — non-manifold edges, boundaries, several pieces — becomes a closed intrinsic
//! surface. A boundary edge glues a triangle's front to its own back; a manifold edge glues the
//! outward copies together and the inward ones together; an edge with k triangles glues each
//! triangle's side to the side of its neighbour around the edge.

use glam::DVec3;

use super::intrinsic::IntrinsicMesh;

/// The tufted cover of the triangles `triangles` over `positions` (triangles with three distinct
/// corners; the cover's edge lengths are the Euclidean ones). Triangle `2 f` is face `f` as given,
/// `2 f + 1` its back (reversed) copy.
pub fn tufted_cover(positions: &[DVec3], triangles: &[[usize; 3]]) -> IntrinsicMesh {
    let mut vertices = Vec::with_capacity(2 * triangles.len());
    for &[a, b, c] in triangles {
        vertices.push([a, b, c]);
        vertices.push([a, c, b]);
    }
    let lengths = (0..6 * triangles.len())
        .map(|h| {
            let t = vertices[h / 3];
            positions[t[h % 3]].distance(positions[t[(h + 1) % 3]])
        })
        .collect();
    let mut twin = vec![usize::MAX; 6 * triangles.len()];
    let edges = faces_around_edges(triangles);
    for group in edges.chunk_by(|a, b| a.0 == b.0) {
        let faces: Vec<usize> = group.iter().map(|e| e.1).collect();
        glue_edge(
            positions, triangles, &vertices, group[0].0, &faces, &mut twin,
        );
    }
    IntrinsicMesh {
        vertices,
        lengths,
        twin,
    }
}

/// `((u, v), face)` for every edge side of every face (`u < v`), sorted, so the faces of one
/// edge are adjacent.
fn faces_around_edges(triangles: &[[usize; 3]]) -> Vec<((usize, usize), usize)> {
    let mut edges: Vec<((usize, usize), usize)> = Vec::with_capacity(3 * triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edges.push(((a.min(b), a.max(b)), f));
        }
    }
    edges.sort_unstable();
    edges
}

/// Glues the cover's half-edges along edge `(u, v)`: the faces sorted by their angle about the
/// edge, each face's copy facing the next face glued to that face's copy facing back.
fn glue_edge(
    positions: &[DVec3],
    triangles: &[[usize; 3]],
    cover: &[[usize; 3]],
    (u, v): (usize, usize),
    faces: &[usize],
    twin: &mut [usize],
) {
    let axis = (positions[v] - positions[u]).normalize_or_zero();
    let perpendicular = |f: usize| {
        let apex = triangles[f]
            .into_iter()
            .find(|&x| x != u && x != v)
            .unwrap_or(u);
        let d = positions[apex] - positions[u];
        d - axis * d.dot(axis)
    };
    let reference = perpendicular(faces[0]).normalize_or_zero();
    let binormal = axis.cross(reference);
    let mut around: Vec<(f64, usize)> = faces
        .iter()
        .map(|&f| {
            let d = perpendicular(f);
            (d.dot(binormal).atan2(d.dot(reference)), f)
        })
        .collect();
    around.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for i in 0..around.len() {
        let f = around[i].1;
        let g = around[(i + 1) % around.len()].1;
        let forward = copy_facing(positions, triangles, f, axis, perpendicular(f), true);
        let backward = copy_facing(positions, triangles, g, axis, perpendicular(g), false);
        let h = half_edge_on(cover, forward, u, v);
        let k = half_edge_on(cover, backward, u, v);
        twin[h] = k;
        twin[k] = h;
    }
}

/// The cover triangle of face `f` whose normal points towards increasing angle about `axis`
/// (`forward`) or towards decreasing angle (not `forward`); `d` is the face's direction away from
/// the edge.
fn copy_facing(
    positions: &[DVec3],
    triangles: &[[usize; 3]],
    f: usize,
    axis: DVec3,
    d: DVec3,
    forward: bool,
) -> usize {
    let [a, b, c] = triangles[f].map(|i| positions[i]);
    let normal = (b - a).cross(c - a);
    let front_faces_forward = normal.dot(axis.cross(d)) >= 0.0;
    if front_faces_forward == forward {
        2 * f
    } else {
        2 * f + 1
    }
}

/// The half-edge of cover triangle `t` between `u` and `v` (in either direction).
fn half_edge_on(cover: &[[usize; 3]], t: usize, u: usize, v: usize) -> usize {
    let c = cover[t];
    let k = (0..3)
        .find(|&k| {
            let (a, b) = (c[k], c[(k + 1) % 3]);
            (a, b) == (u, v) || (a, b) == (v, u)
        })
        .unwrap_or(0);
    3 * t + k
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_gluing(m: &IntrinsicMesh) {
        for h in 0..m.twin.len() {
            let t = m.twin[h];
            assert_eq!(m.twin[t], h);
            assert_ne!(t, h);
            assert_eq!(m.tail(h), m.head(t), "half-edge {h}");
            assert_eq!(m.lengths[h], m.lengths[t]);
        }
    }

    #[test]
    fn one_triangle_becomes_a_closed_pillow() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let m = tufted_cover(&p, &[[0, 1, 2]]);
        check_gluing(&m);
        // Every edge of the front is glued to the back.
        for h in 0..3 {
            assert_eq!(m.twin[h] / 3, 1);
        }
    }

    #[test]
    fn three_fins_on_one_edge_glue_in_a_cycle() {
        let p = [
            DVec3::ZERO,
            DVec3::Z,
            DVec3::X,
            DVec3::new(-0.5, 0.8, 0.0),
            DVec3::new(-0.5, -0.8, 0.0),
        ];
        let m = tufted_cover(&p, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        check_gluing(&m);
        // Around the shared edge each face is glued to the two others, never to itself.
        let on_edge = |t: usize| half_edge_on(&m.vertices, t, 0, 1);
        for t in 0..6 {
            assert_ne!(m.twin[on_edge(t)] / 6, t / 2, "copy {t}");
        }
    }

    #[test]
    fn a_thin_kite_flips_to_the_short_diagonal() {
        // p = (0,0), q = (2,0), r = (1,h), s = (1,-h): the long diagonal p-q is not Delaunay.
        let h = 0.2;
        let p = [
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(1.0, h, 0.0),
            DVec3::new(1.0, -h, 0.0),
        ];
        let mut m = tufted_cover(&p, &[[0, 1, 2], [1, 0, 3]]);
        let pq = half_edge_on(&m.vertices, 0, 0, 1);
        assert!(m.cotan_weight(pq) < 0.0);
        let flips = m.flip_to_delaunay();
        assert_eq!(flips, 2, "the front and back sheets each flip once");
        check_gluing(&m);
        let rs: Vec<usize> = (0..m.twin.len())
            .filter(|&e| (m.tail(e).min(m.head(e)), m.tail(e).max(m.head(e))) == (2, 3))
            .collect();
        assert_eq!(rs.len(), 4);
        for e in rs {
            assert!((m.lengths[e] - 2.0 * h).abs() < 1e-12);
        }
        for e in 0..m.twin.len() {
            assert!(m.cotan_weight(e) >= -1e-9, "{e}");
        }
    }
}
