"""The grasp matrix G: stacked contact forces -> object wrench.

Force stacking (the same everywhere in :mod:`fivehand.grasp`): contact i
contributes its force f_i in the object frame (2 or 3 components [N]) and, for
a soft finger, one torsional moment m_i about n_i [N·m]. G maps that vector to
the wrench [f; τ] about the torque reference c, with τ scaled by 1/ρ:

* spatial block  [[I3, 0], [[p_i − c]×, n_i]] / (1, ρ)   (6 × 3 or 6 × 4)
* planar block   [[1, 0], [0, 1], [−r_y, r_x]]            (3 × 2), r = p_i − c

With ρ = 1 (the default here) the wrench is in physical units [N, N·m], which is
what equilibrium G f = −w_ext needs. The blocks are the transposed
:func:`.wrench.moment_blocks`, the same construction as the primitive wrenches.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from .contact import Contact, ContactArrays, contact_arrays
from .wrench import check_torque_length, moment_blocks, torque_reference


def grasp_matrix_from_offsets(
    offsets: np.ndarray, normals: np.ndarray | None = None, soft: np.ndarray | None = None, rho: float = 1.0
) -> np.ndarray:
    """Gᵀ of contacts at ``offsets`` p_i − c, batched: the one construction of the grasp matrix.

    Args:
        offsets: p_i − c, shape (..., m, 3) or (m, 2) planar [m].
        normals: unit inward normals (..., m, 3); read only for soft contacts.
        soft: (m,) bool, True where contact i is a soft finger (one more row, m_n); default none.
        rho: ρ [m] dividing the torque columns; 1 gives physical units.

    Returns:
        Gᵀ, shape (..., Σ n_vars_i, 6) (or (Σ n_vars_i, 3) planar): row j maps force
        coordinate j (contact-major: f_i, then m_i if soft) to its wrench.
    """
    Gt = moment_blocks(offsets, rho)
    *lead, m, d, D = Gt.shape
    if soft is None or not soft.any():
        return Gt.reshape(*lead, m * d, D)
    assert normals is not None, "soft contacts need their normals"
    tors = np.zeros((*lead, m, 1, D))
    tors[..., 0, 3:] = normals / rho
    keep = np.ones((m, d + 1), dtype=bool)
    keep[:, d] = soft
    return np.concatenate([Gt, tors], axis=-2).reshape(*lead, m * (d + 1), D)[..., keep.ravel(), :]


def grasp_matrix_rows(arr: ContactArrays, center: np.ndarray, rho: float = 1.0) -> np.ndarray:
    """Gᵀ, shape (Σ n_vars_i, 3 | 6): row j maps force coordinate j to its wrench."""
    return grasp_matrix_from_offsets(arr.positions - center, arr.normals, arr.soft, rho)


def grasp_matrix(
    contacts: Sequence[Contact], center: npt.ArrayLike | None = None, torque_length: float = 1.0
) -> np.ndarray:
    """The grasp matrix G, shape (3 | 6, Σ n_vars_i).

    Args:
        contacts: m contacts, all planar or all spatial.
        center: torque reference c [m], default the origin.
        torque_length: ρ [m] dividing the torque rows; 1 gives physical units.
    """
    arr = contact_arrays(contacts)
    c = torque_reference(contacts, center)
    rho = check_torque_length(torque_length)
    return grasp_matrix_rows(arr, c, rho).T.copy()
