"""pih: randomized peg-in-hole search campaigns in MuJoCo, with tables beside the papers'."""

__version__ = "0.1.0"
