"""Greedy column coloring of a sparse jacobian (Curtis, Powell and Reid 1974).

Columns that share no row can be evaluated together: one forward seed per color. OpenMDAO's
coloring (``openmdao.utils.coloring._compute_coloring``) does the same greedy assignment with a
column ordering of its own, in Python over scipy row/column extractions: 0.1-0.17 s for the
2396 columns of benchmark P1 at 400 nodes, a quarter of the whole solve. Here each color keeps a
boolean mask of the rows it covers, so each column is one vectorized test against all colors.
Columns are visited by decreasing count of nonzeros (largest first), ties in column order. On the
launchtraj collocation jacobians this gives 14-17 colors where OpenMDAO's incidence-degree order
gives 14-16 (P1 at 49 and 400 nodes: 15 vs 14; seed case: 16 vs 16), in a tenth of the time
(400 nodes: 0.010 s vs 0.146 s); one more forward seed costs far less than the difference.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csc_matrix


def color_columns(pattern) -> list[np.ndarray]:
    """Groups of structurally orthogonal columns (every column in exactly one group).

    Parameters
    ----------
    pattern : scipy sparse matrix (any format) or array
        Its nonzero entries are the jacobian's structure.
    """
    csc = csc_matrix(pattern, dtype=bool)
    csc.eliminate_zeros()
    nrows, ncols = csc.shape
    counts = np.diff(csc.indptr)
    order = np.lexsort((np.arange(ncols), -counts))
    masks = np.zeros((0, nrows), dtype=bool)
    colors = np.zeros(ncols, dtype=int)
    for col in order:
        rows = csc.indices[csc.indptr[col]:csc.indptr[col + 1]]
        if rows.size == 0:  # an empty column: any color (colors[col] stays 0)
            continue
        free = np.flatnonzero(~masks[:, rows].any(axis=1))
        if free.size:
            color = int(free[0])
        else:
            color = masks.shape[0]
            masks = np.vstack([masks, np.zeros((1, nrows), dtype=bool)])
        masks[color, rows] = True
        colors[col] = color
    ncolors = max(masks.shape[0], 1)
    return [np.flatnonzero(colors == k) for k in range(ncolors)]
