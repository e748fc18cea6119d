"""prosim.render layer."""
