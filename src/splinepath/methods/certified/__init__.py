"""The certified method: a front-end's path, a C2 spline fitted along it, certified on the continuous curve."""
