"""Grounding: the robot's semantic map, and the atoms of a command's elements in it (shared/design.md, Grounding)."""
