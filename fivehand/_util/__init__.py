"""Infrastructure shared by every package.

Not part of the public API; the public exceptions are re-exported by :mod:`fivehand`:

- :mod:`.errors`: the exception hierarchy and one-line message formatting;
- :mod:`.validation`: checks of numbers and choices that raise :class:`~fivehand.InvalidParameter`;
- :mod:`.input_limits`: every documented bound on what fivehand reads (files, values, sizes);
- :mod:`.atomic`: atomic writes that replace only regular files;
- :mod:`.progress`: the terminal progress bar;
- :mod:`.lazy`: lazy re-exports of a package's names;
- :mod:`.linalg`: shared linear algebra (the cross-product matrix, null spaces).
"""
