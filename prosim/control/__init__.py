"""prosim.control layer."""
