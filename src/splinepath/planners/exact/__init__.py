"""Exact planners: the tangent-visibility search (complete; it proves "no path"), its lattice bound,
and the exact optimum on shapely's visibility graph."""
