"""Planners over poses (x, y, heading) for robots that are not discs: :mod:`.hybrid_astar`."""
