"""Grid planners: 8-connected A* and any-angle Theta* on one grid search."""
