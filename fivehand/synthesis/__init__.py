"""Grasp synthesis: from a hand and an object to verified, ranked grasps."""
