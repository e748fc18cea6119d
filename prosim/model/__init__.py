"""prosim.model layer."""
