"""Sampling-based planners: RRT, RRT* and PRM*."""
