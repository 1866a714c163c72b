"""The error compliance analysis raises when a grasp leaves the object free to move."""

from __future__ import annotations

import numpy as np

from .._util.errors import FivehandError


class SingularGrasp(FivehandError):
    """The contacts leave the object free along some twists, and the request needs them held.

    Raised when a wrench has a component the grasp stiffness cannot resist (the
    object would accelerate), or when a compliance is asked for along a free
    motion. A grasp whose stiffness K is rank deficient is still analysed: its
    :class:`~fivehand.compliance.GraspStiffness` lists the free motions.

    Attributes:
        what: What was asked, e.g. ``"the displacement under wrench [...]"``.
        free_motions: shape (6, k), twists [m; rad] about the grasp centre that
            the grasp does not resist (``K u = 0``).
    """

    def __init__(self, what: str, free_motions: np.ndarray, hint: str = "") -> None:
        self.what = what
        self.free_motions = np.asarray(free_motions, dtype=float)
        k = self.free_motions.shape[1] if self.free_motions.ndim == 2 else 0
        msg = (
            f"{what} is undefined: the contacts leave the object free along {k} twist(s) "
            f"(columns of free_motions, [m; rad] about the grasp centre)"
        )
        if hint:
            msg += f"; {hint}"
        super().__init__(msg)
