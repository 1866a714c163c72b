"""The seed paper's examples and figures, reproduced with fivehand.

- :mod:`.grasp_examples`: Section 5, the planar grasps of a rectangular and a pyramidal object
  (contacts, the paper's forces checked, the optimal forces, Fig. 6, ``fivehand paper``);
- :mod:`.workspace_figures`: Figs. 2 and 3, the fingertip clouds and the whole-hand hull
  (``fivehand workspace``);
- :mod:`.workspace_outputs`: the results folder of ``fivehand workspace`` (those figures, the
  clouds and their numbers).

Names are imported on first use (matplotlib, scipy and Pinocchio load only then).
"""

from .._util.lazy import attach

_LAZY = {
    **dict.fromkeys(
        ("ASSUMPTIONS", "check_paper_forces", "optimal_forces", "paper_contacts", "write_paper"), "grasp_examples"
    ),
    **dict.fromkeys(("figure_hull", "figure_workspace"), "workspace_figures"),
    "write_workspace_outputs": "workspace_outputs",
}

__getattr__, __dir__ = attach(__name__, _LAZY)

__all__ = sorted(_LAZY)
