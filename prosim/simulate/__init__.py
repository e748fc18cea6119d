"""prosim.simulate layer."""
