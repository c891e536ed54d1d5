"""The command language (frames, groundings, the robot's map it names) and a method's answer."""
