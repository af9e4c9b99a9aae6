#!/usr/bin/env python3
"""Contact forces of a frictionless packing from its geometry alone (issue 4).

Usage: /usr/bin/python3 scripts/isostatic_forces.py PACK.h5 [--json] [--force]
                                                    [--solver auto|dense|sparse] [--rattler-min-contacts M]

An independent check of a granjam packing file (docs/file-format.md) that uses numpy and h5py, and
scipy for large packings (no granjam code):

1. Contacts from positions and radii alone: every pair with overlap R_i + R_j - |r_ij| > 0, r_ij the
   minimum-image vector from x_i to x_j. The file's /contacts/pairs list is not used for the
   geometry; the script reports the pairs where the two sets differ.
2. Rattlers removed iteratively on that geometric graph: grains with fewer than M contacts
   (default M = d + 1, the frictionless rule of docs/analysis.md) are removed with their contacts
   until every remaining grain has at least M. The rest is the backbone: N' grains, M' contacts.
3. The equilibrium matrix A (d N' x M'): column c = (i, j) with unit normal n = r_ij / |r_ij| holds
   -n in the rows of grain i and +n in those of j, so (A f)_g is the net contact force on grain g
   when contact c pushes i and j apart with normal force f_c.
4. Solve A f = 0 together with one equation that fixes the scale,
       sum_c f_c |r_c| = d p V,
   by least squares, the minimum-norm solution: numpy.linalg.lstsq, or for matrices too large to
   hold dense (--solver sparse, chosen by auto above MAX_MATRIX_ENTRIES, e.g. N = 10,000) scipy's
   LSQR; the rank and null space then come from the smallest eigenvalues of A A^T (ARPACK,
   shift-invert) instead of the SVD (sparse_solution below). p is the Love–Weber contact pressure
   tr(sigma)/d with sigma = (1/V) sum_c r (F_n n - F_t) over every contact of the file (the same
   definition as granjam info, (A13) of docs/analysis.md); this single scalar is the only thing taken
   from the file's forces.
5. Compare f_ls with the simulated normal forces f_sim of the same pairs.

When A has a one-dimensional null space (M' - rank A = 1: one state of self-stress, the isostatic
case of a periodic packing, M' = d (N' - 1) + 1), the forces are fixed by the geometry up to their
scale, and the pressure fixes the scale. Each further self-stress leaves one more direction of the
forces undetermined, and the minimum-norm solution need not be the simulated one; `self_stresses`
reports the count, and `null_space_distance` = |f_sim - P f_sim| / |f_sim|, with P the projector on
the null space of A, measures whether f_sim is a self-stress of the geometric network at all, which
holds whatever the count. If every backbone grain meets the static criterion |net force| < tol <F_n>
(tol = the file's attribute force_tolerance, 1e-4 if absent), then |A f_sim| <= tol <F_n> sqrt(N')
and |f_sim| >= <F_n> sqrt(M'), so null_space_distance <= tol sqrt(N'/M') / s_min with s_min the
smallest nonzero singular value of A: `null_space_bound`.

Printed (text, or one JSON object with --json): solver, n, backbone_grains (N'), backbone_contacts (M'),
d_n_backbone (d N', the naive isostatic count; d (N' - 1) + 1 is given too), rank_A,
self_stresses (M' - rank A), condition_A (largest / smallest nonzero singular value of A),
smallest_singular_values, pressure, relative_l2_difference = |f_ls - f_sim| / |f_sim|,
max_difference_over_mean = max_c |f_ls - f_sim| / <f_sim>, correlation (Pearson, f_ls vs f_sim),
and the geometric contact set against the file's. Means and norms are over the backbone contacts.

Exit codes: 0 on success, 2 with one line on stderr for a missing or bad file, a packing with
mu != 0 (unless --force) or a bad option.
"""
import argparse
import json
import math
import os
import sys


def fail(message):
    print(f"isostatic_forces: error: {message}", file=sys.stderr)
    sys.exit(2)


try:
    import numpy as np
    import h5py
except ImportError as exc:  # pragma: no cover - depends on the interpreter
    fail(f"needs numpy and h5py ({exc}); use /usr/bin/python3 (Debian's python3-numpy, python3-h5py)")

# A dense equilibrium matrix above this many entries (8 bytes each, plus the SVD's copies) would
# not fit a small machine; the check is meant for packings of a few thousand grains.
MAX_MATRIX_ENTRIES = 60_000_000


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, like granjam's own commands
        fail(message)


def read_packing(path):
    if not os.path.isfile(path):
        fail(f"'{path}': no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        fail(f"'{path}': not an HDF5 file ({str(exc).splitlines()[0]})")
    with f:
        def dataset(name):
            if name not in f or not isinstance(f[name], h5py.Dataset):
                fail(f"'{path}': not a granjam packing file (no dataset /{name})")
            return np.asarray(f[name][()])

        lengths = dataset("box/lengths").astype(float)
        x = dataset("particles/position").astype(float)
        radius = dataset("particles/radius").astype(float)
        pairs = dataset("contacts/pairs").astype(np.int64)
        fn = dataset("contacts/normal_force").astype(float)
        ft = dataset("contacts/tangential_force").astype(float)
        try:
            dim = int(f.attrs["dim"]) if "dim" in f.attrs else lengths.shape[0] if lengths.ndim == 1 else 0
            mu = float(f.attrs["mu"]) if "mu" in f.attrs else None
            force_tolerance = float(f.attrs["force_tolerance"]) if "force_tolerance" in f.attrs else 1e-4
        except (TypeError, ValueError):
            fail(f"'{path}': the root attributes dim, mu or force_tolerance are not numbers")
    if dim not in (2, 3) or lengths.shape != (dim,):
        fail(f"'{path}': /box/lengths has shape {lengths.shape} for dim {dim}")
    n = radius.shape[0] if radius.ndim == 1 else -1
    if n < 1 or x.shape != (n, dim):
        fail(f"'{path}': /particles/position {x.shape} and /particles/radius {radius.shape} do not match dim {dim}")
    m = pairs.shape[0] if pairs.ndim == 2 else -1
    if m < 0 or pairs.shape != (m, 2) or fn.shape != (m,) or ft.shape != (m, dim):
        fail(f"'{path}': the /contacts datasets have inconsistent shapes")
    if not (np.all(np.isfinite(lengths)) and np.all(lengths > 0) and np.all(np.isfinite(x))
            and np.all(np.isfinite(radius)) and np.all(radius > 0)):
        fail(f"'{path}': non-finite or non-positive box lengths, positions or radii")
    if m and (np.any(pairs[:, 0] >= pairs[:, 1]) or np.any(pairs < 0) or np.any(pairs >= n)):
        fail(f"'{path}': /contacts/pairs must hold rows i < j < N")
    if not (np.all(np.isfinite(fn)) and np.all(np.isfinite(ft))):
        fail(f"'{path}': non-finite contact forces")
    return dict(dim=dim, mu=mu, force_tolerance=force_tolerance, lengths=lengths, x=x, radius=radius, pairs=pairs, fn=fn, ft=ft)


def minimum_image(d, lengths):
    return d - lengths * np.round(d / lengths)


def geometric_contacts(x, radius, lengths, chunk=512):
    """Every pair i < j with R_i + R_j - |r_ij| > 0 (minimum image); brute force in row chunks."""
    n = len(radius)
    found_i, found_j = [], []
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        d = minimum_image(x[None, :, :] - x[start:stop, None, :], lengths)  # x_j - x_i
        dist = np.sqrt(np.einsum("abk,abk->ab", d, d))
        overlap = radius[start:stop, None] + radius[None, :] - dist
        rows = np.arange(start, stop)[:, None]
        hit = (overlap > 0) & (np.arange(n)[None, :] > rows)
        a, b = np.nonzero(hit)
        found_i.append(a + start)
        found_j.append(b)
    i = np.concatenate(found_i)
    j = np.concatenate(found_j)
    order = np.lexsort((j, i))
    return i[order], j[order]


def backbone(n, i, j, min_contacts):
    """m-core of the graph (iterative rattler removal): a mask on grains and one on contacts."""
    alive = np.ones(n, dtype=bool)
    live = np.ones(len(i), dtype=bool)
    while True:
        degree = np.bincount(i[live], minlength=n) + np.bincount(j[live], minlength=n)
        drop = alive & (degree < min_contacts)
        if not drop.any():
            return alive, live
        alive &= ~drop
        live &= alive[i] & alive[j]


def love_weber_pressure(p, V):
    """tr(sigma)/d, sigma_ab = (1/V) sum_c r_a F_b, F = F_n n - F_t: every contact of the file."""
    pairs = p["pairs"]
    if len(pairs) == 0:
        return 0.0
    r = minimum_image(p["x"][pairs[:, 1]] - p["x"][pairs[:, 0]], p["lengths"])
    n = r / np.linalg.norm(r, axis=1)[:, None]
    F = p["fn"][:, None] * n - p["ft"]
    return float(np.einsum("ck,ck->", r, F)) / (p["dim"] * V)


def analyse(p, min_contacts, solver="auto"):
    dim, L, x, radius = p["dim"], p["lengths"], p["x"], p["radius"]
    n = len(radius)
    V = float(np.prod(L))
    gi, gj = geometric_contacts(x, radius, L)
    geo = set(zip(gi.tolist(), gj.tolist()))
    filed = {(int(a), int(b)): k for k, (a, b) in enumerate(p["pairs"])}
    only_geometry = sorted(geo - filed.keys())
    only_file = sorted(filed.keys() - geo)

    alive, live = backbone(n, gi, gj, min_contacts)
    bi, bj = gi[live], gj[live]
    n_b, m_b = int(alive.sum()), int(live.sum())
    out = dict(dim=dim, mu=p["mu"], n=n, geometric_contacts=len(gi), file_contacts=len(filed),
               contacts_only_in_geometry=len(only_geometry), contacts_only_in_file=len(only_file),
               rattler_min_contacts=min_contacts, backbone_grains=n_b, rattlers=n - n_b,
               rattler_fraction=(n - n_b) / n, backbone_contacts=m_b, d_n_backbone=dim * n_b,
               isostatic_contacts_periodic=dim * (n_b - 1) + 1 if n_b else 0,
               z=2 * m_b / n_b if n_b else 0.0)
    if only_geometry or only_file:
        out["contact_set_differs_examples"] = dict(only_in_geometry=[list(c) for c in only_geometry[:5]],
                                                   only_in_file=[list(c) for c in only_file[:5]])
    pressure = love_weber_pressure(p, V)
    out["pressure"] = pressure
    if m_b == 0:
        fail("the packing has no backbone (every grain is a rattler)")
    if not pressure > 0:
        fail(f"the Love–Weber pressure of the file's forces is {pressure:g}, not positive")

    # Backbone grains renumbered 0..N'-1; unit normals from i to j; |r|.
    index = -np.ones(n, dtype=np.int64)
    index[alive] = np.arange(n_b)
    r = minimum_image(x[bj] - x[bi], L)
    length = np.linalg.norm(r, axis=1)
    normal = r / length[:, None]
    # A in coordinate form: column c holds -n in the rows of grain i and +n in those of j.
    cols = np.arange(m_b)
    a_rows = np.concatenate([dim * index[bi] + k for k in range(dim)] + [dim * index[bj] + k for k in range(dim)])
    a_cols = np.concatenate([cols] * (2 * dim))
    a_vals = np.concatenate([-normal[:, k] for k in range(dim)] + [normal[:, k] for k in range(dim)])
    shape = (dim * n_b, m_b)

    # Simulated forces of the same pairs (0 where the file has no such contact).
    f_sim = np.array([p["fn"][filed[c]] if c in filed else 0.0 for c in zip(bi.tolist(), bj.tolist())])

    # Least squares in units of F0 = d p V / sum |r| (the mean force if all were equal); the
    # pressure row is normalised to unit length like the columns of A.
    F0 = dim * pressure * V / length.sum()
    w = 1.0 / np.linalg.norm(length)
    b = np.zeros(shape[0] + 1)
    b[-1] = w * length.sum()
    if solver == "auto":
        solver = "dense" if shape[0] * shape[1] <= MAX_MATRIX_ENTRIES else "sparse"
    if solver == "dense":
        if shape[0] * shape[1] > MAX_MATRIX_ENTRIES:
            fail(f"the equilibrium matrix would be {shape[0]} x {shape[1]}, too large for the dense check (--solver sparse)")
        A = np.zeros(shape)
        A[a_rows, a_cols] = a_vals
        sol = dense_solution(A, w * length, b, f_sim)
        apply_A = lambda f: A @ f
    else:
        sol = sparse_solution(a_rows, a_cols, a_vals, shape, w * length, b, f_sim)
        apply_A = sol.pop("apply_A")
    f_ls = F0 * sol.pop("x_ls")
    rank = sol["rank_A"]

    diff = f_ls - f_sim
    mean_sim = f_sim.mean()
    net = np.linalg.norm(apply_A(f_sim).reshape(n_b, dim), axis=1)
    s_min = sol.pop("s_min")
    out.update(
        solver=solver, rank_A=rank, self_stresses=m_b - rank, rank_augmented=sol["rank_augmented"],
        condition_A=sol["condition_A"], smallest_singular_values=sol["smallest_singular_values"],
        mean_normal_force=float(mean_sim),
        relative_l2_difference=float(np.linalg.norm(diff) / np.linalg.norm(f_sim)),
        max_difference_over_mean=float(np.abs(diff).max() / mean_sim),
        correlation=float(np.corrcoef(f_ls, f_sim)[0, 1]) if m_b > 1 else None,
        least_squares_residual=float(np.linalg.norm(apply_A(f_ls)) / (np.linalg.norm(f_ls) or 1.0)),
        negative_least_squares_forces=int((f_ls < 0).sum()),
        null_space_distance=sol["null_space_distance"],
        force_tolerance=p["force_tolerance"],
        null_space_bound=float(p["force_tolerance"] * math.sqrt(n_b / m_b) / s_min) if s_min else None,
        sim_force_residual=float(net.max() / mean_sim),
    )
    out["zero_modes"] = sol["zero_modes"]
    return out


def dense_solution(A, scale_row, b, f_sim):
    """numpy.linalg: lstsq for the minimum-norm solution, the SVD for rank and null space."""
    B = np.vstack([A, scale_row[None, :]])
    x_ls, _, rank_B, _ = np.linalg.lstsq(B, b, rcond=None)
    _, s, vt = np.linalg.svd(A, full_matrices=True)
    tol = s.max() * max(A.shape) * np.finfo(float).eps
    rank = int((s > tol).sum())
    null = vt[rank:]  # rows: orthonormal basis of the self-stresses
    proj = null.T @ (null @ f_sim)
    return dict(x_ls=x_ls, rank_A=rank, rank_augmented=int(rank_B), zero_modes=A.shape[0] - rank,
                condition_A=float(s[0] / s[rank - 1]) if rank else None,
                smallest_singular_values=[float(v) for v in np.sort(s[:rank])[:3]],
                s_min=float(s[rank - 1]) if rank else None,
                null_space_distance=float(np.linalg.norm(f_sim - proj) / np.linalg.norm(f_sim)))


# Sparse mode: how many of the smallest eigenvalues of A A^T it computes, and the singular value
# (relative to the largest) below which a mode counts as a zero mode of A^T.
SPARSE_EIGENVALUES = 16
SPARSE_ZERO_MODE = 1e-7


def sparse_solution(a_rows, a_cols, a_vals, shape, scale_row, b, f_sim):
    """scipy.sparse, for equilibrium matrices too large to hold dense (N of 10^4 and more):

    - f_ls: LSQR (Paige & Saunders 1982) on [A; scale row] from x = 0, whose iterates stay in the
      row space, so it converges to the same minimum-norm solution as lstsq;
    - rank: the zero modes of A^T (floppy modes and the d translations) are the zero eigenvalues of
      the d N' x d N' matrix K = A A^T; the SPARSE_EIGENVALUES smallest come from ARPACK in
      shift-invert mode (K + sigma I factorised by SuperLU), and those with sqrt(lambda) below
      SPARSE_ZERO_MODE s_max count: rank A = d N' - zero modes;
    - null_space_distance: (I - P) f_sim = A^+ (A f_sim), again the minimum-norm LSQR solution.
    """
    try:
        import scipy.sparse as sp
        import scipy.sparse.linalg as sla
    except ImportError as exc:  # pragma: no cover - depends on the interpreter
        fail(f"the sparse solver needs scipy ({exc}); use /usr/bin/python3 with Debian's python3-scipy")
    A = sp.csr_matrix((a_vals, (a_rows, a_cols)), shape=shape)
    B = sp.vstack([A, sp.csr_matrix(scale_row[None, :])]).tocsr()
    lsqr = dict(atol=1e-14, btol=1e-14, conlim=1e14, iter_lim=50 * shape[1])
    x_ls = sla.lsqr(B, b, **lsqr)[0]
    K = (A @ A.T).tocsc()
    s_max = math.sqrt(float(sla.eigsh(K, k=1, which="LA", return_eigenvectors=False)[0]))
    k = min(SPARSE_EIGENVALUES, shape[0] - 1)
    lam = np.sort(sla.eigsh(K, k=k, sigma=-1e-9 * s_max**2, which="LM", return_eigenvectors=False))
    sing = np.sqrt(np.clip(lam, 0.0, None))
    zero = int((sing < SPARSE_ZERO_MODE * s_max).sum())
    if zero == k:
        fail(f"all {k} smallest eigenvalues of A A^T are zero modes: the backbone is floppy beyond what the sparse check counts")
    rank = shape[0] - zero
    nonzero = sing[zero:]
    g = A @ f_sim
    perp = sla.lsqr(A, g, **lsqr)[0] if np.any(g) else np.zeros_like(f_sim)
    return dict(x_ls=x_ls, rank_A=rank, rank_augmented=None, condition_A=float(s_max / nonzero[0]),
                smallest_singular_values=[float(v) for v in nonzero[:3]], s_min=float(nonzero[0]),
                null_space_distance=float(np.linalg.norm(perp) / np.linalg.norm(f_sim)),
                zero_modes=zero, apply_A=lambda f: A @ f)


TEXT = [
    ("grains", "n"), ("geometric contacts (overlap > 0)", "geometric_contacts"),
    ("file contacts", "file_contacts"), ("pairs only in geometry", "contacts_only_in_geometry"),
    ("pairs only in file", "contacts_only_in_file"), ("rattler rule m", "rattler_min_contacts"),
    ("rattlers", "rattlers"), ("rattler fraction", "rattler_fraction"),
    ("backbone grains N'", "backbone_grains"), ("backbone contacts M'", "backbone_contacts"),
    ("d N'", "d_n_backbone"), ("d (N' - 1) + 1", "isostatic_contacts_periodic"), ("z", "z"),
    ("solver", "solver"), ("rank A", "rank_A"), ("self-stresses M' - rank A", "self_stresses"),
    ("zero modes d N' - rank A", "zero_modes"),
    ("condition of A", "condition_A"), ("smallest singular values", "smallest_singular_values"),
    ("Love-Weber pressure", "pressure"), ("<F_n> (backbone, file)", "mean_normal_force"),
    ("|f_ls - f_sim| / |f_sim|", "relative_l2_difference"),
    ("max |f_ls - f_sim| / <F_n>", "max_difference_over_mean"), ("correlation", "correlation"),
    ("|A f_ls| / |f_ls|", "least_squares_residual"), ("negative f_ls", "negative_least_squares_forces"),
    ("f_sim off the null space of A", "null_space_distance"),
    ("  bound from the static criterion", "null_space_bound"),
    ("max |A f_sim|_grain / <F_n>", "sim_force_residual"),
]


def main(argv=None):
    parser = Parser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("packing", help="granjam packing file (HDF5)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--force", action="store_true", help="also analyse packings with mu != 0")
    parser.add_argument("--solver", choices=("auto", "dense", "sparse"), default="auto",
                        help="dense (numpy SVD and lstsq), sparse (scipy LSQR and ARPACK) or auto: dense "
                             "while the matrix has at most %d entries" % MAX_MATRIX_ENTRIES)
    parser.add_argument("--rattler-min-contacts", type=int, default=None,
                        help="rattler rule m (default d + 1)")
    args = parser.parse_args(argv)
    p = read_packing(args.packing)
    if p["mu"] is None and not args.force:
        fail(f"'{args.packing}': no root attribute mu; the check is for mu = 0 packings (--force to run it anyway)")
    if p["mu"] is not None and p["mu"] != 0 and not args.force:
        fail(f"'{args.packing}': mu = {p['mu']:g}; tangential forces enter the balance, so the forces are not "
             "normal-only (--force to run it anyway)")
    m = args.rattler_min_contacts if args.rattler_min_contacts is not None else p["dim"] + 1
    if m < 1:
        fail(f"--rattler-min-contacts: must be >= 1 (got {m})")
    out = analyse(p, m, args.solver)
    out["file"] = args.packing
    if args.json:
        if out["mu"] is not None and not math.isfinite(out["mu"]):
            out["mu"] = "inf"
        print(json.dumps(out, indent=1))
    else:
        print(f"{args.packing}: {out['dim']}D, mu = {out['mu']}")
        for label, key in TEXT:
            v = out[key]
            if isinstance(v, float):
                v = f"{v:.6g}"
            elif isinstance(v, list):
                v = ", ".join(f"{e:.3g}" for e in v)
            print(f"  {label:34s} {v}")
        if "contact_set_differs_examples" in out:
            print(f"  differing pairs (first 5): {out['contact_set_differs_examples']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
