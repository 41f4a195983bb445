"""Population optimizers over a whole swarm at once."""

from .vct_pso import vct_pso

__all__ = ["vct_pso"]
