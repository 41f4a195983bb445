"""Trajectory optimizers and potential fields: CHOMP, TrajOpt, a potential field."""
