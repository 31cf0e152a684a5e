"""The textbook bone-heat reference (Baran & Popovic 2007) for crates/ossa-io/tests/it/bind.rs.

robust_laplacian (Sharp & Crane 2020) + scipy: H_ii = 1/d_i^2 to the nearest bone segment,
p = 1 on the nearest bone (ties shared), no visibility test, the 4 heaviest weights kept and
renormalized. Coincident vertices are merged first (exact equality), as the Rust side welds.
Reads a JSON job on stdin, writes {"joints": [[...]], "weights": [[...]]} per vertex on stdout.
"""
import json
import sys

import numpy as np
import robust_laplacian
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def segment_distances(points, heads, tails):
    d = tails - heads
    len2 = np.maximum((d * d).sum(axis=1), 1e-300)
    rel = points[:, None, :] - heads[None, :, :]
    s = np.clip((rel * d[None]).sum(axis=2) / len2[None], 0.0, 1.0)
    s[:, (d * d).sum(axis=1) == 0.0] = 0.0
    closest = heads[None] + s[..., None] * d[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=2)


def main():
    job = json.load(sys.stdin)
    verts = np.array(job["positions"], dtype=np.float64)
    faces = np.array(job["triangles"], dtype=np.int64)
    seg = np.array(job["segments"], dtype=np.float64)
    k = int(job["k"])
    welded, inverse = np.unique(verts, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    f = inverse[faces]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    L, M = robust_laplacian.mesh_laplacian(welded, f)
    dist = segment_distances(welded, seg[:, :3], seg[:, 3:])
    dmin = dist.min(axis=1)
    size = np.linalg.norm(verts.max(axis=0) - verts.min(axis=0))
    ties = dist <= dmin[:, None] * (1.0 + 1e-4)
    p = ties / ties.sum(axis=1, keepdims=True)
    h = M.diagonal() / np.maximum(dmin, 1e-6 * size) ** 2
    A = (L + sp.diags(h)).tocsc()
    solve = spla.factorized(A)
    W = np.column_stack([solve(h * p[:, j]) for j in range(seg.shape[0])])
    order = np.argsort(-W, axis=1, kind="stable")[:, :k]
    top = np.take_along_axis(W, order, axis=1).clip(min=0.0)
    top /= top.sum(axis=1, keepdims=True)
    json.dump({"joints": order[inverse].tolist(), "weights": top[inverse].tolist()}, sys.stdout)


if __name__ == "__main__":
    main()
