"""Numbers that can be checked from a scenario file before any run: Chapter 5's bounds on the
CALE solutions of the switched network and its dwell time (`mjsync.analyze.cale`)."""
