"""Values checked at the door: finite numbers and points (:mod:`.numbers`), simple rings (:mod:`.rings`).

The obstacle shapes (:mod:`splinepath.world.shapes`) and the robot's footprint
(:mod:`splinepath.motion.footprint`) read their numbers and outlines through these, so that a bad
value is one sentence naming it. No geometry kernel, no shape kind: a floor below both.
"""
