"""Package data: the fivehand xacro template (shipped in the wheel as fivehand.urdf)."""
