"""The grasp matrix G: stacked contact forces -> object wrench.

Force stacking (the same everywhere in :mod:`fivehand.grasp`): contact i
contributes its force f_i in the object frame (2 or 3 components [N]) and, for
a soft finger, one torsional moment m_i about n_i [N·m]. G maps that vector to
the wrench [f; τ] about the torque reference c, with τ scaled by 1/ρ:

* spatial block  [[I3, 0], [[p_i − c]×, n_i]] / (1, ρ)   (6 × 3 or 6 × 4)
* planar block   [[1, 0], [0, 1], [−r_y, r_x]]            (3 × 2), r = p_i − c

With ρ = 1 (the default here) the wrench is in physical units [N, N·m], which is
what equilibrium G f = −w_ext needs.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..validation import positive_number
from .contact import Contact, check_contacts
from .wrench import torque_reference


def skew(r: np.ndarray) -> np.ndarray:
    """The matrix [r]× with [r]× f = r × f, shape (3, 3)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def contact_block(contact: Contact, center: np.ndarray, rho: float = 1.0) -> np.ndarray:
    """Columns of G for one contact, shape (3, 2) planar or (6, 3 | 4) spatial."""
    r = contact.position - center
    if contact.planar:
        return np.array([[1.0, 0.0], [0.0, 1.0], [-r[1] / rho, r[0] / rho]])
    block = np.vstack([np.eye(3), skew(r) / rho])
    if contact.model == "sfc":
        block = np.hstack([block, np.r_[np.zeros(3), contact.normal / rho][:, None]])
    return block


def force_slices(contacts: Sequence[Contact]) -> list[slice]:
    """Where each contact's coordinates sit in the stacked force vector."""
    out, start = [], 0
    for ct in contacts:
        out.append(slice(start, start + ct.n_vars))
        start += ct.n_vars
    return out


def grasp_matrix(contacts: Sequence[Contact], center=None, torque_length: float = 1.0) -> np.ndarray:
    """The grasp matrix G, shape (3 | 6, Σ n_vars_i).

    Args:
        contacts: m contacts, all planar or all spatial.
        center: torque reference c [m], default the origin.
        torque_length: ρ [m] dividing the torque rows; 1 gives physical units.
    """
    contacts = check_contacts(contacts)
    c = torque_reference(contacts, center)
    rho = positive_number("torque_length", torque_length, "m")
    G = np.hstack([contact_block(ct, c, rho) for ct in contacts])
    return G
