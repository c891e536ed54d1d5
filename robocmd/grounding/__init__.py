"""Grounding: the atoms of a command's elements in the robot's map, its near/far relations, and how well a
reading fits the map (shared/design.md, Grounding). The map format itself is robocmd.language.semantic_map."""
