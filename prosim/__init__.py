"""prosim: try a powered transfemoral prosthesis on a human-inspired hybrid biped in simulation."""

__version__ = "0.1.0"
