"""An example of a user's decentralized law for mjsync, in its own package."""

from consensus_pd.law import ConsensusPD

__all__ = ["ConsensusPD"]
