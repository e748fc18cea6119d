"""prosim.analysis layer."""
